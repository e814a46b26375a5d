//! The micromouse firmware: the code that would be flashed on the thesis'
//! LM3S615 (Cortex-M3, 50 MHz, 32 KB flash, 8 KB SRAM).
//!
//! `#![no_std]`, no allocation, integers only in the maze logic, and no
//! knowledge of any simulator: a board (real or twin) senses walls and
//! drives the moves this crate decides. The data flows
//! maze → brain → motion → board:
//!
//! - [`board`]: the seam to the hardware: the [`Board`] trait, the entry
//!   points a board calls, the receiver codes (start here to port it).
//! - [`config`]: the robot's constants and the acceleration tables.
//! - [`maze`]: cells, directions and the wall byte of thesis §3.
//! - [`flood`]: the step map (flood fill) and the contour map of §4.
//! - [`brain`]: the search strategies (one file each), dead-end and loop
//!   marks, the lost check and the fast-run plans (§3.5–3.6).
//! - [`motion`]: the stepper acceleration table of §4.2, one motor's legs
//!   of steps, the motion queue.
//! - [`run`]: the run state machine (search, fast runs, the way home, the
//!   touch), the moves' geometry and the sensing.
//! - [`navigator`]: the seam through which a host on a serial link may
//!   choose the search's moves instead of the brain.
//! - [`work`]: the main loop's work counter (the twin's MCU time).
//! - [`mock`]: a mock board for tests and examples.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod board;
pub mod brain;
pub mod config;
pub mod flood;
pub mod maze;
pub mod mock;
pub mod motion;
pub mod navigator;
pub mod run;
pub mod work;

pub use board::Board;
pub use brain::{
    Brain, ConfigError, Decision, LOST_CONFLICTS, MotionLimits, Move, Outcome, Phase, RECENT,
    RouteKind, SearchConfig, Strategy, Walls,
};
pub use config::{Config, FirmwareError, Tables};
pub use flood::{StepMap, UNREACHABLE, Unknown};
pub use maze::{Cell, CellSet, Dir, MAX_SIDE, Maze, Rel, Side};
pub use motion::accel::AccelTable;
pub use motion::motor::Motor;
pub use navigator::Navigator;
pub use run::{Firmware, Receivers, RunState, Timing};
pub use work::Work;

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
