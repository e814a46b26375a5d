//! The search tree: each cell's parent (the side it was first entered
//! by), two bits a cell, for back-tracking and closed-loop marks.

use super::Brain;
use crate::maze::{Cell, Dir};

impl Brain {
    pub(super) fn parent(&self, cell: Cell) -> Option<Dir> {
        self.has_parent.contains(cell).then(|| {
            let i = cell.index();
            Dir::from_index(self.parents[i / 4] >> (2 * (i % 4)) & 3)
        })
    }

    pub(super) fn set_parent(&mut self, cell: Cell, dir: Dir) {
        if cell == self.start || self.has_parent.contains(cell) {
            return;
        }
        let i = cell.index();
        let shift = 2 * (i % 4);
        self.parents[i / 4] = (self.parents[i / 4] & !(3 << shift)) | ((dir as u8) << shift);
        self.has_parent.insert(cell);
    }
}
