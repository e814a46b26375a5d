//! Fast-run plans over the known maze: the fewest-cell path, and the
//! time-cost path in which straights accelerate and turns cost time; the
//! way home between fast runs.
//!
//! Both plans live in step maps the brain already owns, so the fast run
//! follows them move by move without storing a path.

use super::{Brain, Move, RouteKind};
use crate::flood::{StepMap, UNREACHABLE, Unknown};
use crate::maze::{Cell, CellSet, Dir, Maze, Rel, Side};
use crate::work::Work;

/// The motion limits a time-cost plan assumes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MotionLimits {
    /// Cell pitch, mm (180 in the classic contest).
    pub cell_mm: u32,
    /// Acceleration and deceleration on straights, mm/s².
    pub accel_mm_s2: u32,
    /// Top speed on straights, mm/s.
    pub top_speed_mm_s: u32,
    /// Speed through a 90° turn, mm/s; every straight starts and ends at it.
    pub turn_speed_mm_s: u32,
}

impl MotionLimits {
    /// Time to drive `cells` cells straight, from and to the turn speed,
    /// with a trapezoidal (or triangular) speed profile, in microseconds.
    pub fn straight_us(&self, cells: u32) -> u64 {
        let d = (cells * self.cell_mm) as u64;
        let (a, v0, vmax) = (
            self.accel_mm_s2.max(1) as u64,
            self.turn_speed_mm_s.max(1) as u64,
            self.top_speed_mm_s.max(self.turn_speed_mm_s).max(1) as u64,
        );
        // d = (v² − v0²) / 2a for each of the two ramps.
        // Both ramps together cover 2·(v² − v0²)/2a; kept as 2a × distance.
        let ramps = 2 * (vmax * vmax - v0 * v0);
        if ramps <= 2 * a * d {
            2 * (vmax - v0) * 1_000_000 / a + (2 * a * d - ramps) * 1_000_000 / (2 * a * vmax)
        } else {
            // Peak speed in µm/s, so that the square root keeps precision.
            let peak = ((v0 * v0 + a * d) * 1_000_000).isqrt();
            2 * (peak - v0 * 1000) * 1000 / a
        }
    }

    /// Time of a continuous 90° turn: a quarter circle of half a cell's
    /// radius at the turn speed, less the half cells of straight it
    /// replaces (each cell is already counted in its straight), in µs.
    pub fn turn_us(&self) -> u64 {
        let v = self.turn_speed_mm_s.max(1) as u64;
        // Arc π/2 · (cell/2) against a straight of one cell (two halves).
        let arc = 355 * self.cell_mm as u64 / 452;
        let saved = self.cell_mm as u64;
        (arc * 1_000_000 / v)
            .saturating_sub(saved * 1_000_000 / (v * 2))
            .max(1)
    }
}

/// One straight's time evaluated.
const STRAIGHT: Work = Work {
    rows: 0,
    cells: 0,
    straights: 1,
};

fn passable(maze: &Maze, cell: Cell, dir: Dir) -> bool {
    maze.side(cell, dir) == Side::Open
}

/// The fewest-cell plan: a flood from the goal over known open sides.
/// Returns the path's length in cells from `start`, if the goal is reachable.
fn plan_fewest(map: &mut StepMap, maze: &Maze, goals: &CellSet, start: Cell) -> Option<u16> {
    map.flood(maze, goals, Unknown::Wall, &CellSet::new());
    Some(map.get(start)).filter(|&s| s != UNREACHABLE)
}

/// The next move of a fewest-cell plan: downhill, straight on while
/// straight on stays downhill.
fn next_fewest(map: &StepMap, maze: &Maze, cell: Cell, heading: Dir) -> Option<Move> {
    const ORDER: [Rel; 4] = [Rel::Front, Rel::Right, Rel::Left, Rel::Back];
    let turn = map.downhill(maze, cell, heading, Unknown::Wall, &ORDER)?;
    let dir = heading.turn(turn);
    let mut at = maze.neighbour(cell, dir)?;
    let mut cells = 1u8;
    while map
        .downhill(maze, at, dir, Unknown::Wall, &[Rel::Front])
        .is_some()
    {
        at = maze.neighbour(at, dir)?;
        cells += 1;
    }
    Some(Move { turn, cells })
}

/// The time-cost plan: for every cell and axis, the least time to the
/// goal when the mouse leaves the cell along that axis. `horizontal` and
/// `vertical` hold the two axes, in cost units (see [`TimePlan::plan`]).
struct TimePlan<'a> {
    /// Cost to go when leaving east or west.
    horizontal: &'a mut StepMap,
    /// Cost to go when leaving north or south.
    vertical: &'a mut StepMap,
}

/// The cost unit of a time plan, µs: a millisecond, or coarser where the
/// slowest possible path (every cell a straight and a half turn) would not
/// fit the 16-bit map.
fn unit_us(maze: &Maze, limits: &MotionLimits) -> u64 {
    let cells = (maze.width() * maze.height()) as u64;
    let worst = cells * (limits.straight_us(1) + 2 * limits.turn_us());
    1000u64.max(worst.div_ceil(UNREACHABLE as u64 - 1))
}

impl TimePlan<'_> {
    /// Fills both maps (Dijkstra over cell × axis, with straight runs of any
    /// length as edges, on known open sides only). Returns the plan's time
    /// from `start` in cost units (1 ms, coarser only where a maze's slowest
    /// path would overflow 16 bits), if the goal is reachable.
    fn plan(
        &mut self,
        maze: &Maze,
        goals: &CellSet,
        limits: &MotionLimits,
        start: Cell,
    ) -> Option<u16> {
        let mut done_h = CellSet::new();
        let mut done_v = CellSet::new();
        let inf = CellSet::new();
        // Seed: goal cells cost nothing on either axis.
        self.horizontal.flood(maze, &inf, Unknown::Wall, &inf);
        self.vertical.flood(maze, &inf, Unknown::Wall, &inf);
        for g in goals.iter() {
            self.horizontal.set(g, 0);
            self.vertical.set(g, 0);
        }
        let unit = unit_us(maze, limits);
        let ms = |us: u64| us.div_ceil(unit).min(UNREACHABLE as u64 - 1) as u16;
        let turn = ms(limits.turn_us());
        let states = 2 * (maze.width() * maze.height()) as u32;
        loop {
            // The cheapest state not yet final (O(V) scan: no heap).
            self.horizontal.count(Work {
                cells: states,
                ..Work::default()
            });
            let mut best: Option<(u16, Cell, bool)> = None;
            for c in maze.cells() {
                for (vertical, done) in [(false, &done_h), (true, &done_v)] {
                    let cost = self.axis(vertical).get(c);
                    if cost != UNREACHABLE && !done.contains(c) && best.is_none_or(|b| cost < b.0) {
                        best = Some((cost, c, vertical));
                    }
                }
            }
            let Some((cost, cell, vertical)) = best else {
                break;
            };
            if vertical {
                done_v.insert(cell)
            } else {
                done_h.insert(cell)
            }
            // Predecessors arrive at `cell` along the other axis, then turn
            // (no turn is needed when `cell` is a goal).
            let extra = if goals.contains(cell) { 0 } else { turn };
            let dirs = if vertical {
                [Dir::East, Dir::West]
            } else {
                [Dir::North, Dir::South]
            };
            for back in dirs {
                let mut at = cell;
                for k in 1..=32u32 {
                    if !passable(maze, at, back) {
                        break;
                    }
                    let Some(prev) = maze.neighbour(at, back) else {
                        break;
                    };
                    at = prev;
                    self.horizontal.count(STRAIGHT);
                    let total = cost as u32 + extra as u32 + ms(limits.straight_us(k)) as u32;
                    let total = total.min(UNREACHABLE as u32 - 1) as u16;
                    let map = self.axis_mut(!vertical);
                    if total < map.get(at) {
                        map.set(at, total);
                    }
                }
            }
        }
        let t = self.vertical.get(start).min(self.horizontal.get(start));
        (t != UNREACHABLE).then_some(t)
    }

    fn axis(&self, vertical: bool) -> &StepMap {
        if vertical {
            self.vertical
        } else {
            self.horizontal
        }
    }

    fn axis_mut(&mut self, vertical: bool) -> &mut StepMap {
        if vertical {
            self.vertical
        } else {
            self.horizontal
        }
    }

    /// The next move of the plan from `cell` with `heading`: the straight
    /// (after a turn, if any) that leads along the cheapest way to the goal.
    fn next(
        &mut self,
        maze: &Maze,
        goals: &CellSet,
        limits: &MotionLimits,
        cell: Cell,
        heading: Dir,
    ) -> Option<Move> {
        if goals.contains(cell) {
            return None;
        }
        let unit = unit_us(maze, limits);
        let ms = |us: u64| us.div_ceil(unit).min(UNREACHABLE as u64 - 1) as u16;
        let turn = ms(limits.turn_us()) as u32;
        let mut best: Option<(u32, Move)> = None;
        for dir in Dir::ALL {
            let mut at = cell;
            for k in 1..=32u8 {
                if !passable(maze, at, dir) {
                    break;
                }
                let Some(next) = maze.neighbour(at, dir) else {
                    break;
                };
                at = next;
                let rest = if goals.contains(at) {
                    0
                } else {
                    match self.axis(!dir.is_vertical()).get(at) {
                        UNREACHABLE => continue,
                        c => c as u32 + turn,
                    }
                };
                self.horizontal.count(STRAIGHT);
                let total = rest + ms(limits.straight_us(k as u32)) as u32;
                if best.is_none_or(|b| total < b.0) {
                    best = Some((
                        total,
                        Move {
                            turn: heading.rel_to(dir),
                            cells: k,
                        },
                    ));
                }
                if goals.contains(at) {
                    break;
                }
            }
        }
        best.map(|b| b.1)
    }
}

impl Brain {
    /// Plans a fast run over the known maze from the current cell (the
    /// maps of the search are reused). Returns the plan's length: cells for
    /// [`RouteKind::FewestCells`], time-cost units (1 ms on classic mazes) for [`RouteKind::LeastTime`];
    /// None when no known path leads to the goal.
    pub fn plan_fast_run(&mut self, kind: RouteKind, limits: &MotionLimits) -> Option<u16> {
        match kind {
            RouteKind::FewestCells => plan_fewest(&mut self.map, &self.maze, &self.goals, self.pos),
            RouteKind::LeastTime => TimePlan {
                horizontal: &mut self.map,
                vertical: &mut self.aux,
            }
            .plan(&self.maze, &self.goals, limits, self.pos),
        }
    }

    /// The next move of the planned fast run from the believed position,
    /// which it then updates; None at the goal. `kind` and `limits` must be
    /// those of the last [`Brain::plan_fast_run`].
    pub fn next_fast_move(&mut self, kind: RouteKind, limits: &MotionLimits) -> Option<Move> {
        let mv = match kind {
            RouteKind::FewestCells => next_fewest(&self.map, &self.maze, self.pos, self.heading)?,
            RouteKind::LeastTime => {
                let mut plan = TimePlan {
                    horizontal: &mut self.map,
                    vertical: &mut self.aux,
                };
                plan.next(&self.maze, &self.goals, limits, self.pos, self.heading)?
            }
        };
        self.advance(mv)
    }

    /// Plans the way back to the start over known-open sides, fewest cells
    /// (between fast runs). Returns its length; None when no known path
    /// leads there.
    pub fn plan_home(&mut self) -> Option<u16> {
        let start = self.start_set();
        plan_fewest(&mut self.map, &self.maze, &start, self.pos)
    }

    /// The next move of the way home planned by [`Brain::plan_home`], which
    /// it then follows; None at the start.
    pub fn next_home_move(&mut self) -> Option<Move> {
        let mv = next_fewest(&self.map, &self.maze, self.pos, self.heading)?;
        self.advance(mv)
    }

    /// Moves the believed pose along `mv`.
    fn advance(&mut self, mv: Move) -> Option<Move> {
        self.heading = self.heading.turn(mv.turn);
        for _ in 0..mv.cells {
            self.pos = self.maze.neighbour(self.pos, self.heading)?;
        }
        Some(mv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: MotionLimits = MotionLimits {
        cell_mm: 180,
        accel_mm_s2: 2000,
        top_speed_mm_s: 1000,
        turn_speed_mm_s: 300,
    };

    #[test]
    fn straight_times_follow_constant_acceleration_kinematics() {
        // Triangular profile: peak v = √(v0² + a·d), t = 2(v − v0)/a.
        let d = 180.0_f64;
        let v = (300.0_f64.powi(2) + 2000.0 * d).sqrt();
        let want = 2.0 * (v - 300.0) / 2000.0 * 1e6;
        assert!(
            (LIMITS.straight_us(1) as f64 - want).abs() < 50.0,
            "{}",
            LIMITS.straight_us(1)
        );
        // Trapezoid: ramps of (vmax² − v0²)/2a = 227.5 mm each, then cruise.
        let d = 15.0 * 180.0;
        let ramp = (1000.0_f64.powi(2) - 300.0_f64.powi(2)) / 4000.0;
        let want = (2.0 * 700.0 / 2000.0 + (d - 2.0 * ramp) / 1000.0) * 1e6;
        assert!((LIMITS.straight_us(15) as f64 - want).abs() < 50.0);
        // Longer is slower, but less than proportionally (it accelerates).
        assert!(LIMITS.straight_us(4) > LIMITS.straight_us(2));
        assert!(LIMITS.straight_us(4) < 2 * LIMITS.straight_us(2));
    }

    #[test]
    fn the_time_plan_prefers_one_straight_to_a_staircase_of_equal_length() {
        // A 4 × 4 maze, all open: start (0, 0), goal (3, 3). Every monotone
        // path has 6 cells; the least-time one has the fewest turns (one).
        let mut maze = Maze::new(4, 4).unwrap();
        for c in Maze::new(4, 4).unwrap().cells() {
            for d in Dir::ALL {
                maze.set_wall(c, d, false);
            }
        }
        let mut goals = CellSet::new();
        goals.insert(Cell::new(3, 3));
        let (mut h, mut v) = (StepMap::new(), StepMap::new());
        let mut plan = TimePlan {
            horizontal: &mut h,
            vertical: &mut v,
        };
        let t = plan.plan(&maze, &goals, &LIMITS, Cell::new(0, 0)).unwrap();
        let first = plan
            .next(&maze, &goals, &LIMITS, Cell::new(0, 0), Dir::North)
            .unwrap();
        assert_eq!(
            first,
            Move {
                turn: Rel::Front,
                cells: 3
            }
        );
        let second = plan
            .next(&maze, &goals, &LIMITS, Cell::new(0, 3), Dir::North)
            .unwrap();
        assert_eq!(
            second,
            Move {
                turn: Rel::Right,
                cells: 3
            }
        );
        let want = (2 * LIMITS.straight_us(3) + LIMITS.turn_us()).div_ceil(1000);
        assert!((t as u64).abs_diff(want) <= 2, "{t} vs {want}");
    }

    #[test]
    fn a_turn_costs_its_arc_less_the_straight_half_cells_it_replaces() {
        // Quarter arc of 90 mm at v less the two half cells (180 mm at
        // 2v, as the straights count them): 471 − 300 = 171 ms at 0.3 m/s,
        // 236 − 150 = 86 ms at 0.6 m/s. The firmware takes the arc in
        // whole millimetres (141 of 141.4): up to 1.3 ms less.
        for (v, want_us) in [(300, 171_239), (600, 85_619)] {
            let limits = MotionLimits {
                turn_speed_mm_s: v,
                ..LIMITS
            };
            let arc_us = core::f64::consts::FRAC_PI_2 * 90.0 / v as f64 * 1e6;
            let exact = arc_us - 180.0 / (2.0 * v as f64) * 1e6;
            assert!((exact - want_us as f64).abs() < 1.0, "{exact}");
            assert!(
                (limits.turn_us() as f64 - exact).abs() < 1_500.0,
                "{v} mm/s: {} µs",
                limits.turn_us()
            );
        }
    }
}
