//! Motion: the stepper acceleration table of §4.2, one motor's drive
//! through legs of steps, the queue of segments both motors take their
//! legs from, and the geometry of the moves (straights, arcs, pivots).

pub mod accel;
pub mod motor;
pub(crate) mod queue;
