//! mousetwin: a digital twin of the thesis' stepper-motor micromouse.
//!
//! - [`mazefile`]: reading and writing maze files.
//! - [`validate`]: the rules of a legal classic maze.
//! - [`generate`]: the project's own legal mazes from a seed.
//! - [`grid`]: the grid twin (the firmware brain on a discrete maze).
//! - [`compare`]: algorithms over many mazes, with summaries.
#![warn(missing_docs)]

pub mod compare;
pub mod generate;
pub mod grid;
pub mod mazefile;
pub mod validate;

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
