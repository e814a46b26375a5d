//! Dead-end corridors (§3.5.3) and closed loops without the goal (§3.5.4),
//! marked dead so that the search never targets them again.

use super::{Brain, FRL};
use crate::maze::{Cell, CellSet, Dir, MAX_CELLS};

impl Brain {
    pub(super) fn protected(&self, cell: Cell) -> bool {
        cell == self.start || self.is_goal(cell)
    }

    /// §3.5.3: at a dead end, mark it and the single-path corridor leading
    /// to it.
    pub(super) fn mark_dead_end(&mut self) {
        let mut cell = self.pos;
        if self.protected(cell)
            || !self.maze.is_fully_known(cell)
            || self.maze.open_sides(cell) != 1
        {
            return;
        }
        let mut from: Option<Dir> = None;
        for _ in 0..MAX_CELLS {
            self.dead.insert(cell);
            let Some(dir) = Dir::ALL
                .into_iter()
                .find(|&d| Some(d) != from && self.maze.is_open(cell, d))
            else {
                return;
            };
            let Some(next) = self.maze.neighbour(cell, dir) else {
                return;
            };
            if self.protected(next)
                || self.dead.contains(next)
                || !self.maze.is_fully_known(next)
                || self.maze.open_sides(next) != 2
            {
                return;
            }
            from = Some(dir.opposite());
            cell = next;
        }
    }

    /// §3.5.4: when the current cell closes a loop with a cell visited
    /// before, and no cell of the loop has a way still unexplored and none is
    /// a goal cell, the loop's cells are marked dead.
    pub(super) fn mark_closed_loop(&mut self) {
        let pos = self.pos;
        let Some(parent_dir) = self.parent(pos) else {
            return;
        };
        for dir in Dir::ALL {
            if dir == parent_dir || !self.maze.is_open(pos, dir) {
                continue;
            }
            let Some(other) = self.maze.neighbour(pos, dir) else {
                continue;
            };
            if !(self.has_parent.contains(other) || other == self.start) {
                continue;
            }
            // A child of this cell (walked back from) closes no loop: the
            // two are joined by the tree edge between them.
            if self.parent(other) == Some(dir.opposite()) {
                continue;
            }
            // Both chains up to their common ancestor form the loop.
            let mut on_a = CellSet::new();
            let mut cell = pos;
            on_a.insert(cell);
            while let Some(up) = self.parent(cell).and_then(|d| self.maze.neighbour(cell, d)) {
                if on_a.contains(up) {
                    break;
                }
                on_a.insert(up);
                cell = up;
            }
            let mut loop_cells = CellSet::new();
            let mut cell = other;
            loop {
                loop_cells.insert(cell);
                if on_a.contains(cell) {
                    break;
                }
                match self.parent(cell).and_then(|d| self.maze.neighbour(cell, d)) {
                    Some(up) if !loop_cells.contains(up) => cell = up,
                    _ => return,
                }
            }
            let ancestor = cell;
            let mut cell = pos;
            while cell != ancestor {
                loop_cells.insert(cell);
                match self.parent(cell).and_then(|d| self.maze.neighbour(cell, d)) {
                    Some(up) => cell = up,
                    None => return,
                }
            }
            loop_cells.remove(ancestor);
            let useful = loop_cells.iter().any(|c| {
                self.is_goal(c)
                    || !self.maze.is_fully_known(c)
                    || self.unexplored_branch(c, Dir::North, &FRL).is_some()
            });
            if !useful && !loop_cells.iter().any(|c| self.protected(c)) {
                for c in loop_cells.iter() {
                    self.dead.insert(c);
                }
            }
        }
    }
}
