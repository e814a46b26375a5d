//! The main loop's work, counted as it is done: what a board's profiler
//! (or the twin's MCU-time model) turns into time on the LM3S615, a
//! Cortex-M3 without an FPU or a 64-bit divider.

/// Work done since power-up, by kind; each counter wraps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Work {
    /// Rows a flood level advanced (a frontier row and its neighbours),
    /// summed over the levels: a few shifts and masks on one `u32` each.
    pub rows: u32,
    /// Cells handled one at a time: a flood's wall scan and step writes,
    /// a time plan's scan for its cheapest state.
    pub cells: u32,
    /// Straight-time evaluations of a time plan (64-bit divisions and a
    /// 64-bit square root, in software on the Cortex-M3).
    pub straights: u32,
}

impl Work {
    /// The work done between `earlier` and `self` (both since power-up).
    pub fn since(self, earlier: Work) -> Work {
        Work {
            rows: self.rows.wrapping_sub(earlier.rows),
            cells: self.cells.wrapping_sub(earlier.cells),
            straights: self.straights.wrapping_sub(earlier.straights),
        }
    }

    /// Adds `other`'s counts.
    pub(crate) fn add(&mut self, other: Work) {
        self.rows = self.rows.wrapping_add(other.rows);
        self.cells = self.cells.wrapping_add(other.cells);
        self.straights = self.straights.wrapping_add(other.straights);
    }

    /// Whether nothing was done.
    pub fn is_none(&self) -> bool {
        *self == Work::default()
    }
}
