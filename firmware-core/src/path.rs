//! Fast-run planning over the known maze: the fewest-cell path, and the
//! time-cost path in which straights accelerate and turns cost time.
//!
//! Both plans live in step maps the brain already owns, so the fast run
//! follows them move by move without storing a path.

use crate::flood::{StepMap, UNREACHABLE, Unknown};
use crate::maze::{Cell, CellSet, Dir, Maze, Rel, Side};
use crate::search::Move;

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
        let ramp = (vmax * vmax - v0 * v0) / (2 * a);
        if 2 * ramp <= d {
            2 * (vmax - v0) * 1_000_000 / a + (d - 2 * ramp) * 1_000_000 / vmax
        } else {
            let peak = (v0 * v0 + a * d).isqrt();
            2 * (peak - v0) * 1_000_000 / a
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

fn passable(maze: &Maze, cell: Cell, dir: Dir) -> bool {
    maze.side(cell, dir) == Side::Open
}

/// The fewest-cell plan: a flood from the goal over known open sides.
/// Returns the path's length in cells from `start`, if the goal is reachable.
pub fn plan_fewest(map: &mut StepMap, maze: &Maze, goals: &CellSet, start: Cell) -> Option<u16> {
    map.flood(maze, goals, Unknown::Wall, &CellSet::new());
    Some(map.get(start)).filter(|&s| s != UNREACHABLE)
}

/// The next move of a fewest-cell plan: downhill, straight on while
/// straight on stays downhill.
pub fn next_fewest(map: &StepMap, maze: &Maze, cell: Cell, heading: Dir) -> Option<Move> {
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
/// `vertical` hold the two axes, in milliseconds.
pub struct TimePlan<'a> {
    /// Cost to go when leaving east or west.
    pub horizontal: &'a mut StepMap,
    /// Cost to go when leaving north or south.
    pub vertical: &'a mut StepMap,
}

fn ms(us: u64) -> u16 {
    us.div_ceil(1000).min(UNREACHABLE as u64 - 1) as u16
}

impl TimePlan<'_> {
    /// Fills both maps (Dijkstra over cell × axis, with straight runs of any
    /// length as edges, on known open sides only). Returns the plan's time
    /// from `start` in ms, if the goal is reachable.
    pub fn plan(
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
        let turn = ms(limits.turn_us());
        loop {
            // The cheapest state not yet final (O(V) scan: no heap).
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
    pub fn next(
        &self,
        maze: &Maze,
        goals: &CellSet,
        limits: &MotionLimits,
        cell: Cell,
        heading: Dir,
    ) -> Option<Move> {
        if goals.contains(cell) {
            return None;
        }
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
