//! The physical mouse in its maze: the rapier2d world ([`world`]), the
//! tyres' friction ([`tyre`]), the stepper rotors ([`stepper`]), all three
//! together ([`mouse`]), and the IR sensors as parry ray casts ([`ir`]).

pub mod ir;
pub mod mouse;
pub mod stepper;
pub mod tyre;
pub mod world;
