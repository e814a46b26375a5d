//! The twin's board: what the firmware's [`Board`] trait asks of the
//! LM3S615 board, done against the simulated mouse. Step pulses go to the
//! rotors (through the drivers' faults), the motor timers are due ticks on
//! the event clock, and the IR receivers are sampled by ray casts.

use firmware_core::{Board, Firmware, Motor};
use rand_chacha::ChaCha8Rng;

use super::injector::Injector;
use super::logger::Events;
use crate::log::record::Event;
use crate::physics::ir::{IrSensors, Reading};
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
            hz: timer_hz as f64,
            ticks_per_ms: (timer_hz / 1000).max(1),
        }
    }

    /// The IR interrupt at rest before the start key (from power-up, or
    /// while the handler sets the mouse down) at time `t_s`: the firmware
    /// then has a full vote of samples. Returns the last readings; the
    /// faults begun go to `events`.
    pub fn sample_at_rest(
        &mut self,
        fw: &mut Firmware,
        ir: &IrSensors,
        rng: &mut ChaCha8Rng,
        t_s: f64,
        events: &mut Events,
    ) -> [Reading; 5] {
        let mut readings = [Reading::default(); 5];
        for _ in 0..16 {
            readings = ir.sample(&self.mouse.world, self.mouse.pose(), rng);
            for what in self.faults.corrupt(t_s, &mut readings) {
                events.push(t_s, Event::Fault(what));
            }
            fw.on_sensors(readings.map(|r| r.code));
        }
        readings
    }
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
}
