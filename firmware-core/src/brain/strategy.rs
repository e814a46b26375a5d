//! The five search strategies by name, and which step each takes towards
//! the goal and what it does on reaching it.

use super::{Brain, Phase};
use crate::maze::Rel;

/// A search strategy, selectable by name (see [`Strategy::from_name`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Strategy {
    /// Depth-first: prefer straight, then right, then left; back-track
    /// cell by cell along the path.
    Dfs,
    /// Breadth-first: visit the frontier level by level from the start,
    /// walking over known cells between targets.
    Bfs,
    /// Flood + front-right-left: move to the lowest neighbour of the
    /// optimistic step map, ties front, right, left; after the goal search
    /// back to the start and repeat until the path is proven shortest.
    FloodFrl,
    /// Flood + centripetal rule (the thesis' choice): depth-first with the
    /// quadrant table's preference towards the centre; go back to the last
    /// branch cell over the shortest known path.
    FloodCentripetal,
    /// Reach the goal on the optimistic map, then explore only cells that
    /// can still shorten the best known path until the optimistic and
    /// pessimistic shortest paths agree, then return over known cells.
    Optimal,
}

impl Strategy {
    /// Every strategy, in the thesis' order, then `optimal`.
    pub const ALL: [Strategy; 5] = [
        Strategy::Dfs,
        Strategy::Bfs,
        Strategy::FloodFrl,
        Strategy::FloodCentripetal,
        Strategy::Optimal,
    ];

    /// The strategy's name on the command line and in scene files.
    pub const fn name(self) -> &'static str {
        match self {
            Strategy::Dfs => "dfs",
            Strategy::Bfs => "bfs",
            Strategy::FloodFrl => "flood-frl",
            Strategy::FloodCentripetal => "flood-centripetal",
            Strategy::Optimal => "optimal",
        }
    }

    /// The strategy called `name`, if any.
    pub fn from_name(name: &str) -> Option<Strategy> {
        Strategy::ALL.into_iter().find(|s| s.name() == name)
    }
}

impl Brain {
    /// One step of the strategy towards the goal: a side to leave by, or
    /// None when the phase changed (the caller decides again).
    pub(super) fn step_to_goal(&mut self) -> Option<Rel> {
        match self.strategy {
            Strategy::Dfs => self.depth_first_step(),
            Strategy::FloodCentripetal => self.centripetal_step(),
            Strategy::Bfs => self.breadth_first_step(),
            Strategy::FloodFrl | Strategy::Optimal => self.optimistic_step_to_goal(),
        }
    }

    /// The goal is reached: `optimal` explores on, `flood-frl` searches back
    /// unless its path is already proven, the others return to the start.
    pub(super) fn reached_goal(&mut self) {
        self.cells_to_goal.get_or_insert(self.moves);
        // `proven` floods a map: only `flood-frl` asks.
        let proven = self.strategy == Strategy::FloodFrl && self.proven();
        self.phase = match self.strategy {
            Strategy::Optimal => Phase::Explore,
            Strategy::FloodFrl if !proven => Phase::SearchBack,
            _ => Phase::ToStart,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strategy_names_round_trip() {
        for s in Strategy::ALL {
            assert_eq!(Strategy::from_name(s.name()), Some(s));
        }
        assert_eq!(Strategy::from_name("astar"), None);
    }
}
