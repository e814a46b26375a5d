//! The physical mouse in its maze: the rapier2d world ([`world`]), the
//! tyres' friction ([`tyre`]) under the loads weight transfer leaves on
//! them ([`load`]), the stepper rotors ([`stepper`]), all together
//! ([`mouse`]), and the IR sensors as parry ray casts ([`ir`]).

pub mod ir;
pub mod load;
pub mod mouse;
pub mod stepper;
pub mod tyre;
pub mod world;
