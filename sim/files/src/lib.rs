//! The files of the micromouse twin, read with errors that name the file,
//! the line and what was expected (never a panic):
//!
//! - [`mazefile`]: maze files (mazefiles text, kerikun11 `.maze`, mms
//!   `.map` and `.num`), read and written.
//! - [`robot`]: robot files (RON): every physical and firmware parameter,
//!   the firmware's in [`profiles`] that may build on one another.
//! - [`scene`]: scene files (RON): maze, robot, algorithm, runs, seed,
//!   touches and [`fault`]s.
//! - [`ron_file`]: reading RON with located errors.
//!
//! A crate of its own so that the readers build (and fuzz) without the
//! physics and the loggers.
#![warn(missing_docs)]

pub mod fault;
pub mod mazefile;
pub mod profiles;
pub mod robot;
pub mod ron_file;
pub mod scene;
