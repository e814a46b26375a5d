//! `flood-frl` and `optimal`: moves downhill on the optimistic step map
//! (unknown sides open), ties front, right, left; `flood-frl` searches back
//! to the start and out again until its path is proven, `optimal` explores
//! only cells that may still shorten the best known path.

use super::{Brain, FRL, Phase};
use crate::flood::{UNREACHABLE, Unknown};
use crate::maze::{CellSet, Rel};

impl Brain {
    /// Shortest start–goal length taking unknown sides as `unknown`.
    pub(super) fn path_length(&mut self, unknown: Unknown) -> u16 {
        self.aux
            .flood(&self.maze, &self.goals, unknown, &CellSet::new());
        self.aux.get(self.start)
    }

    /// True when the optimistic and pessimistic shortest paths agree.
    pub(super) fn proven(&mut self) -> bool {
        let pessimistic = self.path_length(Unknown::Wall);
        pessimistic != UNREACHABLE && pessimistic == self.path_length(Unknown::Open)
    }

    pub(super) fn optimistic_step_to_goal(&mut self) -> Option<Rel> {
        self.map
            .flood(&self.maze, &self.goals, Unknown::Open, &CellSet::new());
        if self.map.get(self.pos) == UNREACHABLE {
            return self.give_up();
        }
        self.map
            .downhill(&self.maze, self.pos, self.heading, Unknown::Open, &FRL)
    }

    /// `optimal` after the goal: go to the nearest cell that could still lie
    /// on a path shorter than the best known one.
    pub(super) fn explore_step(&mut self) -> Option<Rel> {
        let best = self.path_length(Unknown::Wall);
        if best == UNREACHABLE {
            // The goal was reached, so a known path exists; a map that lost
            // it contradicts itself.
            self.phase = Phase::ToStart;
            return None;
        }
        let none = CellSet::new();
        self.aux
            .flood(&self.maze, &self.goals, Unknown::Open, &none);
        let start = self.start_set();
        self.map.flood(&self.maze, &start, Unknown::Open, &none);
        let mut candidates = CellSet::new();
        for c in self.maze.cells() {
            let (to_goal, from_start) = (self.aux.get(c), self.map.get(c));
            if !self.maze.is_fully_known(c)
                && to_goal != UNREACHABLE
                && from_start != UNREACHABLE
                && (to_goal as u32 + from_start as u32) < best as u32
            {
                candidates.insert(c);
            }
        }
        if candidates.is_empty() {
            self.phase = Phase::ToStart;
            return None;
        }
        self.map
            .flood(&self.maze, &candidates, Unknown::Open, &none);
        let rel = self
            .map
            .downhill(&self.maze, self.pos, self.heading, Unknown::Open, &FRL);
        if rel.is_none() {
            self.phase = Phase::ToStart;
        }
        rel
    }

    /// `flood-frl` after the goal: downhill on the optimistic map to the
    /// start.
    pub(super) fn search_back_step(&mut self) -> Option<Rel> {
        let start = self.start_set();
        self.map
            .flood(&self.maze, &start, Unknown::Open, &CellSet::new());
        self.map
            .downhill(&self.maze, self.pos, self.heading, Unknown::Open, &FRL)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::brain;
    use super::super::{Decision, Move, Strategy, Walls};
    use crate::maze::{Cell, Dir, Rel};

    #[test]
    fn optimistic_flood_walks_straight_to_the_goal_of_an_open_maze() {
        let mut b = brain(Strategy::Optimal, 7, 0, Dir::North);
        for step in 0..7 {
            b.sense(Walls::default());
            assert_eq!(
                b.decide(),
                Decision::Go(Move {
                    turn: Rel::Front,
                    cells: 1
                }),
                "step {step}"
            );
        }
        assert_eq!(b.position(), Cell::new(7, 7));
    }
}
