//! The seam between the firmware and the board it runs on: what the board
//! does for the firmware ([`Board`]), the entry points it calls, and the
//! receiver codes it delivers.
//!
//! ## Implementing a board
//!
//! A board (the LM3S615 in the thesis' mouse, the physics twin's simulated
//! board, a test's mock) owns the hardware; the firmware owns every
//! decision. The board calls four entry points of [`crate::Firmware`]:
//!
//! | when | entry point | on the LM3S615 |
//! | --- | --- | --- |
//! | the start key is pressed (and again after the handler's touch) | [`crate::Firmware::start`] | GPIO interrupt of the key |
//! | a motor's timer reaches the count it was armed with | [`crate::Firmware::on_timer`] | Timer0 / Timer1 compare match |
//! | the five receivers have been read | [`crate::Firmware::on_sensors`] | the IR modulation timer, once per modulation period (1 200 µs), when the receivers' outputs are valid |
//! | nothing else is pending | [`crate::Firmware::poll`] | the main loop |
//!
//! and implements [`Board`]:
//!
//! - [`Board::pulse`] issues one step pulse (and the direction line) to a
//!   motor's driver; it must not block.
//! - [`Board::arm`] programs the motor's timer to fire `counts` ticks of
//!   the timer clock ([`crate::Config::timer_hz`]) after now, replacing any
//!   match still pending, or stops the timer (`None`). The firmware arms a
//!   timer only from its own entry points.
//! - [`Board::millis`] is the time since power-up in milliseconds (SysTick),
//!   for the competition's time limit.
//! - [`Board::ir_settings`] sets up the next modulation period's bursts:
//!   for each receiver, the setting (carrier detuning and LED drive) its
//!   LED fires at. On the LM3S615 that is the PWM carrier and the D/A
//!   drive, programmed before the period begins.
//!
//! The receivers are digital (thesis §1): one burst at one setting tells
//! whether a wall is nearer than that setting's distance. Setting `k` of a
//! receiver is bit `k` of its code in table 4.2 ([`SIDE_FAR`] is the side
//! receivers' setting 0, the near bit of [`SIDE_NEAR`] their setting 1;
//! [`DIAG_CLOSE`] the diagonals' only one; [`FRONT_WALL`], [`FRONT_EDGE`],
//! [`FRONT_EDGE_FAST`], [`FRONT_NEAR`] the front's 0, 1, 2, 3).
//! [`crate::Firmware::on_sensors`] takes, in [`SENSORS`] order, whether
//! each receiver detected at the setting the firmware asked for in that
//! period; a full scan of a
//! receiver's levels takes as many periods as it has settings, and the
//! firmware chooses the schedule. The interrupts must not preempt each
//! other (one priority level, as on the thesis board), and the main loop
//! must run between them so that decisions are taken in time: a decision
//! is asked for eight steps before the cell edge it is needed at.
//!
//! The twin's board is `mousetwin`'s `twin::board`; the firmware's own unit
//! tests use a documented mock (`run::mock`).

use crate::motion::motor::Motor;

/// Sensor order in a sample, thesis §1: left (U1), front-left (U2), front
/// (U3), front-right (U4), right (U5).
pub const SENSORS: usize = 5;

/// Receiver codes of a side sensor (U1, U5), thesis table 4.2: no wall.
pub const SIDE_NONE: u8 = 0x00;

/// Side sensor: a wall, farther than the centred distance.
pub const SIDE_FAR: u8 = 0x01;

/// Side sensor: a wall at the centred distance or nearer.
pub const SIDE_NEAR: u8 = 0x03;

/// Diagonal sensor (U2, U4) bit: too close to that side's wall.
pub const DIAG_CLOSE: u8 = 0x01;

/// Front sensor (U3) bit: a wall ahead, within the next cell.
pub const FRONT_WALL: u8 = 0x01;

/// Front sensor bit (the twin's addition to table 4.2): the wall ahead is
/// as near as it is before the edge of the cell it closes, on the
/// straight the search's turns leave there.
pub const FRONT_EDGE: u8 = 0x02;

/// Front sensor bit (the twin's addition to table 4.2): the wall ahead is
/// as near as it is just before the edge of the cell it closes, on the
/// shorter straight a fast run's clothoid turns leave there.
pub const FRONT_EDGE_FAST: u8 = 0x04;

/// Front sensor bit (the twin's addition to table 4.2): the wall is at the
/// alignment distance.
pub const FRONT_NEAR: u8 = 0x08;

/// What the board does for the firmware.
pub trait Board {
    /// Issues one step pulse to `motor`.
    fn pulse(&mut self, motor: Motor, forward: bool);
    /// Arms `motor`'s timer to match `counts` ticks after now, or stops it.
    fn arm(&mut self, motor: Motor, counts: Option<u32>);
    /// Milliseconds since power-up.
    fn millis(&self) -> u32;
    /// The setting each receiver's LED fires at in the next modulation
    /// period (bit `k` of its code is setting `k`).
    fn ir_settings(&mut self, settings: [u8; SENSORS]);
}
