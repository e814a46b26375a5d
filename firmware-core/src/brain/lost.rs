//! Sensing a cell against the map: a reading that contradicts it, the
//! lost check over the last cells, and forgetting them (when lost, and on
//! the handler's touch).

use super::{Brain, Phase, Walls};
use crate::flood::{UNREACHABLE, Unknown};
use crate::maze::{CellSet, Rel, Side};

/// Cells whose readings the brain keeps in mind to judge whether it is lost.
pub const RECENT: usize = 4;

/// Readings contradicting the map, among the last [`RECENT`] cells, that
/// make the brain declare itself lost. One is resolved (the later reading
/// wins: a false wall seen once is corrected when it is seen again).
pub const LOST_CONFLICTS: u32 = 2;

impl Brain {
    /// Records the walls seen from the current cell. The side behind the
    /// mouse is the one it came through, open unless it is the outer wall.
    /// A reading that differs from what the map knew replaces it, and
    /// counts towards [`Outcome::Lost`].
    pub fn sense(&mut self, walls: Walls) {
        let (pos, h) = (self.pos, self.heading);
        let mut conflict = false;
        for (rel, wall) in [
            (Rel::Left, walls.left),
            (Rel::Front, walls.front),
            (Rel::Right, walls.right),
        ] {
            let dir = h.turn(rel);
            let before = self.maze.side(pos, dir);
            conflict |= before != Side::Unknown && (before == Side::Wall) != wall;
            self.maze.set_wall(pos, dir, wall);
        }
        self.conflicts = self.conflicts << 1 | conflict as u8;
        self.recent.rotate_right(1);
        self.recent[0] = Some((pos, h));
        let window = (1u8 << RECENT) - 1;
        if (self.conflicts & window).count_ones() >= LOST_CONFLICTS {
            self.declare_lost();
            return;
        }
        self.mark_dead_end();
        self.mark_closed_loop();
    }

    /// The readings of the last cells cannot be trusted: forget them and
    /// the dead-end marks (which may rest on them), and stop.
    fn declare_lost(&mut self) {
        self.lost = true;
        self.forget_recent();
    }

    /// Forgets the walls read in the last cells and the dead-end marks.
    pub(super) fn forget_recent(&mut self) {
        for (cell, h) in self.recent.iter_mut().filter_map(Option::take) {
            for rel in [Rel::Left, Rel::Front, Rel::Right] {
                self.maze.forget_wall(cell, h.turn(rel));
            }
        }
        self.dead = CellSet::new();
        self.conflicts = 0;
    }

    /// The handler has put the mouse back in the start cell, facing its
    /// start heading (a touch, thesis §5): the map is kept, and the search
    /// (or the runs) go on from there.
    ///
    /// Something went wrong before the touch, so the walls read in the last
    /// cells are forgotten; when the known walls then no longer hold a path
    /// to the goal, the search looks for the goal again.
    pub fn restart(&mut self) {
        self.forget_recent();
        self.pos = self.start;
        self.heading = self.start_heading;
        self.lost = false;
        self.no_path = false;
        self.backtrack_to = None;
        if self.phase != Phase::ToGoal && self.path_length(Unknown::Wall) == UNREACHABLE {
            self.phase = Phase::ToGoal;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{CORRIDOR, brain};
    use super::super::{Decision, Outcome, Strategy, Walls};
    use crate::maze::{Cell, Dir, Side};

    #[test]
    fn one_reading_against_the_map_is_resolved_by_the_later_one() {
        let mut b = brain(Strategy::FloodFrl, 0, 0, Dir::North);
        b.sense(CORRIDOR);
        assert_eq!(b.maze().side(Cell::new(0, 0), Dir::East), Side::Wall);
        // Back at (0, 0) the east side reads open this time.
        b.sense(Walls {
            right: false,
            ..CORRIDOR
        });
        assert_eq!(b.maze().side(Cell::new(0, 0), Dir::East), Side::Open);
        assert!(matches!(b.decide(), Decision::Go(_)));
    }

    #[test]
    fn readings_against_the_map_in_two_of_four_cells_mean_lost() {
        let mut b = brain(Strategy::FloodFrl, 0, 0, Dir::North);
        b.sense(CORRIDOR);
        // The outer wall on the left reads open: one conflict.
        b.sense(Walls {
            left: false,
            ..CORRIDOR
        });
        assert!(matches!(b.decide(), Decision::Go(_)));
        let at = b.position();
        b.sense(CORRIDOR);
        // Back in (0, 0) facing north again: its east wall now reads open.
        b.restart();
        b.sense(Walls {
            left: false,
            ..CORRIDOR
        });
        b.sense(Walls {
            right: false,
            ..CORRIDOR
        });
        assert_eq!(b.decide(), Decision::Finished(Outcome::Lost));
        // The cells read while lost are forgotten, the outer wall is kept.
        assert_eq!(b.maze().side(Cell::new(0, 0), Dir::East), Side::Unknown);
        assert_eq!(b.maze().side(Cell::new(0, 0), Dir::West), Side::Wall);
        // A touch puts it back at the start, and the search goes on.
        b.restart();
        assert_eq!((b.position(), b.heading()), (Cell::new(0, 0), Dir::North));
        b.sense(CORRIDOR);
        assert!(matches!(b.decide(), Decision::Go(_)));
        assert_ne!(at, Cell::new(0, 0));
    }
}
