//! Many runs and what they show: algorithms over mazes ([`compare`]),
//! physics runs over mazes ([`batch`]) and over parameter values
//! ([`sweep`]), pictures of a batch ([`report`]), the real-time benchmark
//! ([`bench`]), the physics against first principles
//! ([`physics_checks`]), and the least time physics allows along a fast
//! run's path ([`bound`]).

pub mod batch;
pub mod bench;
pub mod bound;
pub mod compare;
pub mod physics_checks;
pub mod report;
pub mod sweep;
