//! The twin's board: what the firmware's [`Board`] trait asks of the
//! LM3S615 board, done against the simulated mouse. Step pulses go to the
//! rotors (through the drivers' faults), the motor timers are due ticks on
//! the event clock, and the IR receivers are sampled by ray casts.

use firmware_core::{Board, Firmware, Motor};

use super::injector::Injector;
use crate::physics::ir::Reading;
use crate::physics::mouse::Mouse;

/// The board side: step pulses to the rotors (through the drivers'
/// faults), timers on the event clock.
pub(super) struct SimBoard<'m> {
    /// The mouse the pulses drive.
    pub mouse: &'m mut Mouse,
    /// The scene's faults on the board's side.
    pub faults: Injector,
    /// When each motor's timer is due, ticks.
    pub due: [Option<u64>; 2],
    /// The clock, ticks of the timer clock since power-up.
    pub now: u64,
    /// The setting each receiver's LED bursts at in the next period.
    pub settings: [u8; 5],
    hz: f64,
    ticks_per_ms: u64,
}

impl<'m> SimBoard<'m> {
    /// The board of `mouse` with a `timer_hz` timer clock, at power-up.
    pub fn new(mouse: &'m mut Mouse, faults: Injector, timer_hz: u64) -> SimBoard<'m> {
        SimBoard {
            mouse,
            faults,
            due: [None; 2],
            now: 0,
            settings: [0; 5],
            hz: timer_hz as f64,
            ticks_per_ms: (timer_hz / 1000).max(1),
        }
    }
}

/// `readings` with the codes the firmware reads now (for the logs).
pub(super) fn with_codes(mut readings: [Reading; 5], fw: &Firmware) -> [Reading; 5] {
    for (r, code) in readings.iter_mut().zip(fw.levels()) {
        r.code = code;
    }
    readings
}

impl Board for SimBoard<'_> {
    fn pulse(&mut self, motor: Motor, forward: bool) {
        // The rotors are integrated up to each pulse, so that it lands on
        // its tick; between pulses nothing changes what drives them.
        let t = self.now as f64 / self.hz;
        self.mouse.advance_rotors(t);
        if !self.faults.drops(motor, t) {
            self.mouse.pulse(motor, forward);
        }
    }
    fn arm(&mut self, motor: Motor, counts: Option<u32>) {
        self.due[motor as usize] = counts.map(|c| self.now + c.max(1) as u64);
    }
    fn millis(&self) -> u32 {
        (self.now / self.ticks_per_ms) as u32
    }
    fn ir_settings(&mut self, settings: [u8; 5]) {
        self.settings = settings;
    }
}
