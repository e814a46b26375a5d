//! The event clock, on the timer clock's ticks (50 MHz on the thesis
//! board): each motor's compare match fires the firmware's timer interrupt
//! at exactly the tick it programmed, the IR sample interrupt fires once
//! per sample period, and the main loop runs after an interrupt when it is
//! free, and when the pass it is busy with ends ([`super::mcu`]).
//! Physics steps at a fixed rate between them; the rotors are integrated
//! up to each step pulse so that every pulse lands on its tick.

use firmware_core::{Motor, Navigator};

use super::{Twin, board};
use crate::log::record::Event;

/// The clock's rates, in ticks, and the next IR sample.
pub(super) struct Clock {
    /// Ticks per second (the board's timer clock).
    pub hz: u64,
    /// Ticks per physics step.
    pub phys_ticks: u64,
    /// Ticks per IR modulation period.
    pub ir_ticks: u64,
    /// Ticks from a burst to the interrupt that reads it.
    pub latency_ticks: u64,
    /// When the next IR burst is due.
    pub next_ir: u64,
    /// The competition's time limit.
    pub limit_ticks: u64,
}

impl Clock {
    /// The clock of a `timer_hz` board stepping physics at `physics_hz`,
    /// bursting the IR every `ir_period_us` and reading it `latency_us`
    /// later, for `time_limit_s`.
    pub fn new(
        timer_hz: u64,
        physics_hz: f64,
        (ir_period_us, latency_us): (u64, u64),
        time_limit_s: f64,
    ) -> Clock {
        let f = timer_hz;
        let dt = 1.0 / physics_hz;
        let ir_ticks = (f * ir_period_us / 1_000_000).max(1);
        Clock {
            hz: f,
            phys_ticks: (f as f64 * dt).round().max(1.0) as u64,
            ir_ticks,
            latency_ticks: (f * latency_us / 1_000_000).min(ir_ticks - 1),
            next_ir: ir_ticks,
            limit_ticks: (time_limit_s * f as f64) as u64,
        }
    }

    /// `ticks` in seconds.
    pub fn secs(&self, ticks: u64) -> f64 {
        ticks as f64 / self.hz as f64
    }

    /// The end of the physics step under way at `now`.
    pub fn step_end(&self, now: u64) -> u64 {
        now - now % self.phys_ticks + self.phys_ticks
    }
}

impl Twin<'_, '_> {
    /// Fires every interrupt due up to `end`, in tick order: the motors'
    /// timers, then the IR burst and the IR interrupt that reads an
    /// earlier one; then the main loop if it is free and has been woken.
    pub(super) fn interrupts_until(&mut self, end: u64, mut nav: Option<&mut dyn Navigator>) {
        loop {
            let next = [
                self.board.due[0],
                self.board.due[1],
                Some(self.clock.next_ir),
                self.ir_burst.map(|(at, _)| at),
                self.mcu.busy_until,
            ]
            .into_iter()
            .flatten()
            .min()
            .expect("the IR clock always runs");
            if next > end {
                break;
            }
            self.board.now = next;
            // The main loop has something new to look at after an
            // interrupt, or when its pass ends (a burst alone changes
            // nothing the firmware sees).
            let mut woken = self.mcu.busy_until == Some(next);
            for motor in [Motor::Left, Motor::Right] {
                if self.board.due[motor as usize] == Some(next) {
                    self.board.due[motor as usize] = None;
                    self.fw.on_timer(motor, &mut self.board);
                    self.mcu.timer_isr(motor, next);
                    woken = true;
                }
            }
            if let Some((at, readings)) = self.ir_burst
                && at == next
            {
                self.ir_burst = None;
                self.fw
                    .on_sensors(readings.map(|r| r.detected()), &mut self.board);
                self.mcu.ir_isr(next);
                if self.events.on() {
                    // Only the logs show them.
                    self.last_ir = board::with_codes(readings, &self.fw);
                }
                woken = true;
            }
            if self.clock.next_ir == next {
                let p = self.board.mouse.pose();
                let world = &self.board.mouse.world;
                let settings = self.board.settings;
                let mut readings = self.ir.sample(world, p, settings, &mut self.rng);
                let t = self.clock.secs(next);
                for what in self.board.faults.corrupt(t, &mut readings) {
                    self.events.push(t, Event::Fault(what));
                }
                self.ir_burst = Some((next + self.clock.latency_ticks, readings));
                self.clock.next_ir += self.clock.ir_ticks;
            }
            if woken && self.mcu.free(next) {
                match nav {
                    Some(ref mut n) => self.fw.poll_navigated(&mut self.board, &mut **n),
                    None => self.fw.poll(&mut self.board),
                }
                self.mcu.ran(&self.fw, next);
            }
        }
    }
}
