//! The search frontier (cells still worth entering) and walks to it over
//! known open sides, shared by the depth- and breadth-first strategies.

use super::{Brain, FRL, Phase};
use crate::flood::{UNREACHABLE, Unknown};
use crate::maze::{Cell, CellSet, Dir, Rel};

impl Brain {
    /// An open neighbour not yet fully known and not marked dead, by the
    /// fork preference.
    pub(super) fn unexplored_branch(&self, cell: Cell, heading: Dir, order: &[Rel]) -> Option<Rel> {
        order.iter().copied().find(|&rel| {
            let dir = heading.turn(rel);
            self.maze.is_open(cell, dir)
                && self
                    .maze
                    .neighbour(cell, dir)
                    .is_some_and(|n| self.worth_entering(n))
        })
    }

    /// A cell still worth entering: one with unknown sides (not marked
    /// dead), or, while looking for the goal, a goal cell (the mouse must be
    /// in it, however well its walls are known).
    pub(super) fn worth_entering(&self, cell: Cell) -> bool {
        (!self.maze.is_fully_known(cell) && !self.dead.contains(cell))
            || (self.phase == Phase::ToGoal && self.is_goal(cell))
    }

    /// The cells worth entering that are reachable over known open sides
    /// (the search frontier). Leaves the known-cell distances from the start
    /// in `aux`.
    pub(super) fn frontier(&mut self) -> CellSet {
        let start = self.start_set();
        self.aux
            .flood(&self.maze, &start, Unknown::Wall, &CellSet::new());
        let mut set = CellSet::new();
        for c in self.maze.cells() {
            if self.aux.get(c) != UNREACHABLE && self.worth_entering(c) {
                set.insert(c);
            }
        }
        set
    }

    /// One step towards the nearest of `targets` over known open sides (the
    /// last step may enter an unexplored target). Gives up when none is left.
    pub(super) fn step_to_known(&mut self, targets: &CellSet) -> Option<Rel> {
        if targets.is_empty() {
            return self.give_up();
        }
        self.map
            .flood(&self.maze, targets, Unknown::Wall, &CellSet::new());
        match self
            .map
            .downhill(&self.maze, self.pos, self.heading, Unknown::Wall, &FRL)
        {
            Some(rel) => {
                let dir = self.heading.turn(rel);
                if let Some(next) = self.maze.neighbour(self.pos, dir)
                    && self.worth_entering(next)
                {
                    self.set_parent(next, dir.opposite());
                }
                Some(rel)
            }
            None => self.give_up(),
        }
    }
}
