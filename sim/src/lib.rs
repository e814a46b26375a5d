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
pub mod mms;
pub mod physics;
pub mod study;
pub mod twin;

pub use mousetwin_files::{fault, mazefile, robot, ron_file, scene};

use physics::world::{CELL_M, WALL_M};

/// The firmware constants a scene flashes: its robot's profile, on the classic
/// pitch (every maze is built at it), with the scene's fast runs and time
/// limit. Both twins run the firmware with them.
pub fn firmware_config(loaded: &scene::Loaded) -> firmware_core::Config {
    let scene = &loaded.scene;
    loaded.robot.firmware_config(
        loaded.firmware(),
        (CELL_M * 1000.0) as u32,
        WALL_M * 1000.0,
        scene.fast_runs,
        scene.time_limit_s,
    )
}
