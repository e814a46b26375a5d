//! `bfs`: breadth-first; the next target is the frontier level nearest
//! the start, walked to over known cells (the thesis' back and forth).

use super::Brain;
use crate::maze::{CellSet, Rel};

impl Brain {
    /// One breadth-first step towards the nearest level of the frontier.
    pub(super) fn breadth_first_step(&mut self) -> Option<Rel> {
        // `frontier` leaves the distances from the start in `aux`.
        let frontier = self.frontier();
        let level = frontier.iter().map(|c| self.aux.get(c)).min();
        let mut targets = CellSet::new();
        for c in frontier.iter().filter(|&c| Some(self.aux.get(c)) == level) {
            targets.insert(c);
        }
        self.step_to_known(&targets)
    }
}
