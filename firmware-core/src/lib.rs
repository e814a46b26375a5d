//! The micromouse firmware: the code that would be flashed on the thesis'
//! LM3S615 (Cortex-M3, 50 MHz, 32 KB flash, 8 KB SRAM).
//!
//! `#![no_std]`, no allocation, integers only in the maze logic, and no
//! knowledge of any simulator: a board (real or twin) senses walls and
//! drives the moves this crate decides.
//!
//! - [`maze`]: cells, directions and the wall byte of thesis §3.
//! - [`flood`]: the step map (flood fill) and the contour map of §4.
//! - [`search`]: the search strategies and the search-run brain (§3.5–3.6).
//! - [`path`]: fast-run plans, fewest cells and least time.
//! - [`accel`]: the stepper acceleration table of §4.2.
//! - [`motor`]: one stepper's drive, legs of steps under a speed profile.
//! - [`run`]: the run state machine and the board's entry points.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod accel;
pub mod flood;
pub mod maze;
pub mod motor;
pub mod path;
pub mod run;
pub mod search;

pub use accel::AccelTable;
pub use flood::{StepMap, UNREACHABLE, Unknown};
pub use maze::{Cell, CellSet, Dir, MAX_SIDE, Maze, Rel, Side};
pub use motor::Motor;
pub use path::MotionLimits;
pub use run::{Board, Config, Firmware, FirmwareError, RunState, Tables};
pub use search::{
    Brain, Decision, LOST_CONFLICTS, Move, Outcome, Phase, RECENT, RouteKind, SearchConfig,
    Strategy, Walls,
};

#[cfg(test)]
mod tests {
    extern crate std;

    #[test]
    fn the_whole_brain_fits_the_lm3s615_budget() {
        // 8 KiB SRAM less 2 KiB of stack.
        let size = core::mem::size_of::<crate::Brain>();
        std::println!("brain: {size} bytes");
        assert!(size <= 6 * 1024, "brain takes {size} bytes");
    }
}
