//! Flood fill (the step map) and the thesis' contour map (§4).
//!
//! The flood is a breadth-first search run a whole frontier at a time on
//! bit rows: each maze row is one `u32`, so one level of the search is a few
//! shifts and masks per row. It needs no queue (two 128-byte frontiers on the
//! stack), which keeps the firmware inside the LM3S615's 8 KiB. A level
//! advances only the rows its frontier is in and their neighbours, so a
//! fill costs O(levels × rows touched + cells).

use crate::maze::{Cell, CellSet, Dir, MAX_CELLS, MAX_SIDE, Maze, Rel, Side};
use crate::work::Work;

/// The step value of a cell the flood did not reach.
pub const UNREACHABLE: u16 = u16::MAX;

/// How a flood treats sides that have not been seen yet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unknown {
    /// Unknown sides are taken as open: the optimistic map of the thesis'
    /// flood algorithm (fig. 3.16).
    Open,
    /// Unknown sides are taken as walls: only what is known to be open counts.
    Wall,
}

/// Steps from every cell to the nearest source of the last flood, and
/// the work its fills have cost.
#[derive(Clone)]
pub struct StepMap {
    steps: [u16; MAX_CELLS],
    work: Work,
}

impl PartialEq for StepMap {
    /// Maps are equal when their steps are (whatever they cost).
    fn eq(&self, other: &StepMap) -> bool {
        self.steps == other.steps
    }
}

impl Eq for StepMap {}

impl Default for StepMap {
    fn default() -> Self {
        StepMap::new()
    }
}

impl StepMap {
    /// A map with every cell unreachable.
    pub const fn new() -> StepMap {
        StepMap {
            steps: [UNREACHABLE; MAX_CELLS],
            work: Work {
                rows: 0,
                cells: 0,
                straights: 0,
            },
        }
    }

    /// The work this map's fills (and the planners writing it) have cost.
    pub fn work(&self) -> Work {
        self.work
    }

    /// Counts planner work done on this map.
    pub(crate) fn count(&mut self, work: Work) {
        self.work.add(work);
    }

    /// Steps from `cell` to the nearest source ([`UNREACHABLE`] if none).
    pub fn get(&self, cell: Cell) -> u16 {
        self.steps[cell.index()]
    }

    /// Overwrites the value of `cell` (for planners that fill the map
    /// themselves).
    pub(crate) fn set(&mut self, cell: Cell, steps: u16) {
        self.steps[cell.index()] = steps;
    }

    /// The thesis' contour value (`MapStep`) of `cell` after a flood from
    /// the start: start = 1, one more per cell, `0xff` when unreachable or
    /// farther than a byte holds.
    pub fn contour(&self, cell: Cell) -> u8 {
        match self.get(cell) {
            s if s >= 0xfe => 0xff,
            s => s as u8 + 1,
        }
    }

    /// Fills the map with the breadth-first distance, in cells, from the
    /// nearest cell of `sources`. `blocked` cells are never entered (unless
    /// they are sources). Passage between two cells follows their shared
    /// side, with unknown sides taken as `unknown` says.
    pub fn flood(&mut self, maze: &Maze, sources: &CellSet, unknown: Unknown, blocked: &CellSet) {
        let (w, h) = (maze.width(), maze.height());
        let inside = low_bits(w);
        // Passable sides: east[y] bit x joins (x, y)-(x+1, y); north[y] bit x
        // joins (x, y)-(x, y+1).
        let mut east = [0u32; MAX_SIDE];
        let mut north = [0u32; MAX_SIDE];
        let pass = |side: Side| match side {
            Side::Open => true,
            Side::Wall => false,
            Side::Unknown => unknown == Unknown::Open,
        };
        for cell in maze.cells() {
            let bit = 1u32 << cell.x;
            if pass(maze.side(cell, Dir::East)) && (cell.x as usize) + 1 < w {
                east[cell.y as usize] |= bit;
            }
            if pass(maze.side(cell, Dir::North)) && (cell.y as usize) + 1 < h {
                north[cell.y as usize] |= bit;
            }
        }
        self.steps[..h * MAX_SIDE].fill(UNREACHABLE);
        let mut seen = CellSet::new();
        let mut frontier = CellSet::new();
        for y in 0..h {
            frontier.set_row(y, sources.row(y) & inside);
            seen.set_row(y, frontier.row(y) | blocked.row(y));
        }
        let inside_rows = low_bits(h);
        let mut step: u16 = 0;
        let mut work = Work {
            rows: 0,
            cells: (w * h) as u32,
            straights: 0,
        };
        // Rows of the frontier holding a cell (bit y: row y). The frontier
        // and the next one take turns in two sets; only the rows in
        // `active` (and their neighbours) are ever read or written, so a
        // level touches no other row.
        let mut active = (0..h).fold(0u32, |a, y| a | ((frontier.row(y) != 0) as u32) << y);
        let mut sets = [frontier, CellSet::new()];
        while active != 0 {
            let [a, b] = &mut sets;
            let (frontier, next) = if step.is_multiple_of(2) {
                (a, b)
            } else {
                (b, a)
            };
            for y in ones(active) {
                for x in ones(frontier.row(y)) {
                    self.steps[y * MAX_SIDE + x] = step;
                    work.cells += 1;
                }
            }
            // Only a frontier row and its neighbours can gain cells.
            let rows = (active | active << 1 | active >> 1) & inside_rows;
            work.rows += rows.count_ones();
            let was = active;
            active = 0;
            for y in ones(rows) {
                let cur = frontier.row(y);
                let mut bits = ((cur & east[y]) << 1) | ((cur >> 1) & east[y]);
                if y > 0 {
                    bits |= frontier.row(y - 1) & north[y - 1];
                }
                if y + 1 < h {
                    bits |= frontier.row(y + 1) & north[y];
                }
                bits &= inside & !seen.row(y);
                next.set_row(y, bits);
                seen.set_row(y, seen.row(y) | bits);
                active |= ((bits != 0) as u32) << y;
            }
            // Emptied, the frontier's set holds the level after next.
            for y in ones(was) {
                frontier.set_row(y, 0);
            }
            step += 1;
        }
        self.work.add(work);
    }

    /// The direction, relative to `heading`, of the neighbour of `cell`
    /// that is one step nearer the sources, passing sides as `unknown` says
    /// and never into `blocked`. Ties go to the earliest entry of `order`.
    /// None when `cell` is unreachable or is itself a source.
    pub fn downhill(
        &self,
        maze: &Maze,
        cell: Cell,
        heading: Dir,
        unknown: Unknown,
        order: &[Rel],
    ) -> Option<Rel> {
        let here = self.get(cell);
        if here == UNREACHABLE || here == 0 {
            return None;
        }
        order.iter().copied().find(|&rel| {
            let dir = heading.turn(rel);
            let passable = match maze.side(cell, dir) {
                Side::Open => true,
                Side::Wall => false,
                Side::Unknown => unknown == Unknown::Open,
            };
            passable
                && maze
                    .neighbour(cell, dir)
                    .is_some_and(|n| self.get(n) == here - 1)
        })
    }
}

/// A mask of the lowest `n` bits (`n` ≤ 32): a maze's columns or rows.
fn low_bits(n: usize) -> u32 {
    if n >= MAX_SIDE {
        u32::MAX
    } else {
        (1u32 << n) - 1
    }
}

/// The set bits of `mask`, lowest first: a row's cells, a level's rows.
fn ones(mut mask: u32) -> impl Iterator<Item = usize> {
    core::iter::from_fn(move || {
        (mask != 0).then(|| {
            let i = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            i
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 4 × 4 maze of thesis §3.4.2 (figures 3.3–3.10): the walk the
    /// thesis describes, with (0, 2) walled off.
    fn thesis_4x4() -> Maze {
        let mut m = Maze::new(4, 4).unwrap();
        let open = [
            (0, 0, Dir::East),
            (1, 0, Dir::North),
            (1, 1, Dir::West),
            (1, 0, Dir::East),
            (2, 0, Dir::North),
            (2, 0, Dir::East),
            (3, 0, Dir::North),
            (3, 1, Dir::North),
            (3, 2, Dir::North),
            (3, 3, Dir::West),
            (2, 1, Dir::North),
            (1, 2, Dir::North),
            (1, 3, Dir::West),
            (2, 2, Dir::West),
        ];
        for y in 0..4 {
            for x in 0..4 {
                for d in Dir::ALL {
                    m.set_wall(Cell::new(x, y), d, true);
                }
            }
        }
        for (x, y, d) in open {
            m.set_wall(Cell::new(x, y), d, false);
        }
        m
    }

    #[test]
    fn contour_map_matches_the_thesis_example() {
        let maze = thesis_4x4();
        let mut start = CellSet::new();
        start.insert(Cell::new(0, 0));
        let mut map = StepMap::new();
        map.flood(&maze, &start, Unknown::Wall, &CellSet::new());
        assert_eq!(map.contour(Cell::new(0, 0)), 1);
        assert_eq!(map.contour(Cell::new(1, 0)), 2);
        assert_eq!(map.contour(Cell::new(1, 1)), 3);
        assert_eq!(map.contour(Cell::new(0, 1)), 4);
        assert_eq!(map.contour(Cell::new(2, 0)), 3);
        assert_eq!(map.contour(Cell::new(3, 3)), 7, "thesis: (3,3) = 7");
        assert_eq!(map.contour(Cell::new(2, 3)), 8, "thesis: (2,3) = 8");
        assert_eq!(map.contour(Cell::new(0, 2)), 0xff, "thesis: (0,2) = 0xff");
    }

    #[test]
    fn optimistic_flood_is_manhattan_distance_to_the_goal_in_an_unknown_maze() {
        // Thesis fig. 3.16: unknown walls taken as open, goal cells = 0.
        let maze = Maze::new(16, 16).unwrap();
        let mut goal = CellSet::new();
        for (x, y) in [(7, 7), (7, 8), (8, 7), (8, 8)] {
            goal.insert(Cell::new(x, y));
        }
        let mut map = StepMap::new();
        map.flood(&maze, &goal, Unknown::Open, &CellSet::new());
        for c in maze.cells() {
            let want = [(7, 7), (7, 8), (8, 7), (8, 8)]
                .iter()
                .map(|&(x, y)| c.manhattan(Cell::new(x, y)))
                .min()
                .unwrap();
            assert_eq!(map.get(c) as u32, want, "{c:?}");
        }
        assert_eq!(map.get(Cell::new(0, 0)), 14);
        // Taken as walls, nothing but the goal is reachable.
        map.flood(&maze, &goal, Unknown::Wall, &CellSet::new());
        assert_eq!(map.get(Cell::new(0, 0)), UNREACHABLE);
    }

    #[test]
    fn flood_spans_a_32x32_maze_and_respects_blocked_cells() {
        let maze = Maze::new(32, 32).unwrap();
        let mut src = CellSet::new();
        src.insert(Cell::new(0, 0));
        let mut blocked = CellSet::new();
        for y in 0..31 {
            blocked.insert(Cell::new(1, y));
        }
        let mut map = StepMap::new();
        map.flood(&maze, &src, Unknown::Open, &blocked);
        assert_eq!(map.get(Cell::new(31, 31)), 62);
        // Around the blocked column: up 31, across, down again.
        assert_eq!(map.get(Cell::new(2, 0)), 31 + 2 + 31);
        assert_eq!(map.get(Cell::new(1, 5)), UNREACHABLE);
    }

    #[test]
    fn a_flood_advances_only_the_rows_its_frontier_touches() {
        // A corridor along the bottom row of a 32 × 32 maze: each of its
        // 32 levels advances that row and the one above it, not all 32
        // (a search decision on a 32 × 32 maze floods a few hundred
        // levels; at every row each, it outlasted its eight steps).
        let maze = Maze::new(32, 32).unwrap();
        let mut src = CellSet::new();
        src.insert(Cell::new(0, 0));
        let mut blocked = CellSet::new();
        for y in 1..32 {
            blocked.set_row(y, u32::MAX);
        }
        let mut map = StepMap::new();
        map.flood(&maze, &src, Unknown::Open, &blocked);
        assert_eq!(map.get(Cell::new(31, 0)), 31);
        assert_eq!(map.get(Cell::new(31, 1)), UNREACHABLE);
        assert_eq!(map.work().rows, 32 * 2);
        assert_eq!(map.work().cells, 32 * 32 + 32);
    }

    #[test]
    fn downhill_prefers_the_first_direction_of_the_order_on_ties() {
        let maze = Maze::new(16, 16).unwrap();
        let mut goal = CellSet::new();
        goal.insert(Cell::new(8, 8));
        let mut map = StepMap::new();
        map.flood(&maze, &goal, Unknown::Open, &CellSet::new());
        let c = Cell::new(0, 0);
        let frl = [Rel::Front, Rel::Right, Rel::Left, Rel::Back];
        assert_eq!(
            map.downhill(&maze, c, Dir::North, Unknown::Open, &frl),
            Some(Rel::Front)
        );
        assert_eq!(
            map.downhill(&maze, c, Dir::South, Unknown::Open, &frl),
            Some(Rel::Left)
        );
        assert_eq!(
            map.downhill(&maze, Cell::new(8, 8), Dir::North, Unknown::Open, &frl),
            None
        );
    }
}
