//! `dfs`: depth-first, front before right before left at a fork;
//! back-track cell by cell along the search tree.

use super::{Brain, FRL};
use crate::maze::Rel;

impl Brain {
    /// One depth-first step: an unexplored branch if there is one, else one
    /// cell back towards the root. At the root (the start, as after a
    /// touch) the rest of the frontier is reached over known cells.
    pub(super) fn depth_first_step(&mut self) -> Option<Rel> {
        if let Some(rel) = self.take_branch(&FRL) {
            return Some(rel);
        }
        match self.parent(self.pos) {
            Some(dir) => Some(self.heading.rel_to(dir)),
            None => {
                let frontier = self.frontier();
                self.step_to_known(&frontier)
            }
        }
    }

    /// Leaves by the first unexplored branch in `order`, if any, and makes
    /// the current cell its parent.
    pub(super) fn take_branch(&mut self, order: &[Rel; 4]) -> Option<Rel> {
        let rel = self.unexplored_branch(self.pos, self.heading, order)?;
        self.backtrack_to = None;
        let dir = self.heading.turn(rel);
        if let Some(next) = self.maze.neighbour(self.pos, dir) {
            self.set_parent(next, dir.opposite());
        }
        Some(rel)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{CORRIDOR, brain};
    use super::super::{Decision, Move, Phase, Strategy};
    use crate::maze::{Dir, Rel};

    #[test]
    fn depth_first_search_goes_on_from_the_start_after_a_touch() {
        let mut b = brain(Strategy::Dfs, 0, 0, Dir::North);
        // Six cells up a corridor.
        for _ in 0..6 {
            b.sense(CORRIDOR);
            assert!(matches!(b.decide(), Decision::Go(_)));
        }
        // Picked up and put back at the start: the last four cells read
        // are forgotten, (0, 1) is still known and has nothing new, and
        // the start has no parent to back-track to; the frontier beyond
        // is reached over known cells.
        b.restart();
        b.sense(CORRIDOR);
        assert_eq!(
            b.decide(),
            Decision::Go(Move {
                turn: Rel::Front,
                cells: 1
            })
        );
        assert_eq!(b.phase(), Phase::ToGoal);
    }
}
