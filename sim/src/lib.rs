//! mousetwin: a digital twin of the thesis' stepper-motor micromouse.
//!
//! - [`mazefile`]: reading and writing maze files; [`robot`], [`scene`]:
//!   the RON robot and scene files ([`ron_file`] reads them). These four
//!   are the `mousetwin-files` crate, re-exported.
//! - [`validate`]: the rules of a legal classic maze.
//! - [`generate`]: the project's own legal mazes from a seed.
//! - [`grid`]: the grid twin (the firmware brain on a discrete maze).
//! - [`compare`]: algorithms over many mazes, with summaries.
//! - [`world`]: the rapier2d maze and body; [`tyre`]: friction impulses;
//!   [`stepper`]: rotors following step pulses; [`mouse`]: all three together;
//!   [`ir`]: the IR sensors as parry ray casts; [`fault`]: faults injected
//!   on the board's side.
//! - [`twin`]: the physics twin (event clock, firmware, judge).
//! - [`checks`]: physics validation against first principles.
//! - [`record`]: what a run's logs receive; [`mcap_log`] writes them to
//!   MCAP, [`rerun_log`] to the Rerun viewer; [`picture`] draws a run (SVG).
//! - [`batch`]: physics runs over many mazes; [`sweep`]: over parameter
//!   values; [`bench`]: the real-time benchmark.
#![warn(missing_docs)]

pub mod batch;
pub mod bench;
pub mod checks;
pub mod compare;
pub mod fault;
pub mod generate;
pub mod grid;
pub mod ir;
pub mod mcap_log;
pub mod mouse;
pub mod picture;
pub mod record;
pub mod rerun_log;
pub mod stepper;
pub mod sweep;
pub mod twin;
pub mod tyre;
pub mod validate;
pub mod world;

pub use mousetwin_files::{mazefile, robot, ron_file, scene};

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
