//! The navigator seam: the search's moves chosen outside the firmware's
//! own brain. On a board it is a host on a serial link (a mouse program
//! speaking the mms protocol, say); in the twin, `mousetwin mms
//! --physics`. The firmware still senses every cell it enters (the
//! brain's map is what the navigator is shown), keeps its lost check, and
//! drives each move with its own motion and posture control.

use crate::brain::Brain;
use crate::maze::Rel;

/// What chooses the moves of a navigated run (see
/// [`crate::Firmware::poll_navigated`]).
pub trait Navigator {
    /// A decision point: the mouse is about to enter
    /// `brain.position()` facing `brain.heading()`, and the brain has
    /// sensed that cell's walls. The move out of it, relative to the
    /// heading (one cell; into a wall the brain knows it is refused, and
    /// the run stops as stuck), or None to stop at the cell's centre and
    /// end the run ([`crate::Outcome::Navigated`]).
    fn next_move(&mut self, brain: &Brain) -> Option<Rel>;
}
