//! mousetwin: a digital twin of the thesis' stepper-motor micromouse.
//!
//! The data flows maze file → brain → motion → board ↔ twin → log:
//!
//! - [`mazefile`], [`robot`], [`scene`], [`fault`] (read by [`ron_file`]):
//!   the files, from the `mousetwin-files` crate, re-exported.
//! - [`maze`]: finding maze files, the rules of a legal maze, generated mazes.
//! - [`grid`]: the grid twin: the firmware's brain on a discrete maze.
//! - [`physics`]: the rapier2d world, tyres, stepper rotors and IR rays.
//! - [`twin`]: the physics twin: the unchanged firmware on a simulated
//!   board ([`twin::board`]), the event clock, the judge, the faults.
//! - [`log`]: what runs record (MCAP, Rerun, SVG pictures).
//! - [`study`]: many runs: compare, batch, sweep, benchmarks, and the
//!   physics checked against first principles.
#![warn(missing_docs)]

pub mod grid;
pub mod log;
pub mod maze;
pub mod physics;
pub mod study;
pub mod twin;

pub use mousetwin_files::{fault, mazefile, robot, ron_file, scene};

use firmware_core::MotionLimits;

/// The motion limits the grid twin's time-cost plan assumes: 180 mm cells,
/// 2 m/s² (0.29 g, well inside μ·g = 6.87 m/s² for μ = 0.7), 1 m/s top
/// speed, 0.3 m/s through turns.
pub const GRID_LIMITS: MotionLimits = MotionLimits {
    cell_mm: 180,
    accel_mm_s2: 2000,
    top_speed_mm_s: 1000,
    turn_speed_mm_s: 300,
};
