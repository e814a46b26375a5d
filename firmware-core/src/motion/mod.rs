//! Motion: the stepper acceleration table of §4.2, one motor's drive
//! through legs of steps, the queue of segments both motors take their
//! legs from, and the continuous turns' legs.

pub mod accel;
pub mod arc;
pub mod motor;
pub(crate) mod queue;
