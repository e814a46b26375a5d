//! Many runs and what they show: algorithms over mazes ([`compare`]),
//! physics runs over mazes ([`batch`]) and over parameter values
//! ([`sweep`]), pictures of a batch ([`report`]), the real-time benchmark
//! ([`bench`]), and the physics against first principles
//! ([`physics_checks`]).

pub mod batch;
pub mod bench;
pub mod compare;
pub mod physics_checks;
pub mod report;
pub mod sweep;
