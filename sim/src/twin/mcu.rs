//! The MCU's time: the main loop's counted work turned into clock cycles
//! by the robot file's model, the interrupts' cycles taken from it, and
//! how close each release of decided motion came to the moment the motors
//! would have run out.
//!
//! A main-loop pass that does work (or decides motion) keeps the main loop
//! busy for its cycles; the next pass, which releases the motion to the
//! motors, runs only then. Interrupts go on meanwhile and lengthen the
//! busy time by their own cycles. The firmware says at each release how
//! many steps the motor nearest the end of its motion had left; the twin
//! times those steps on the motor's timer: the deadline margin.

use firmware_core::{Firmware, Motor, Work};
use serde::Serialize;

use crate::robot::Mcu as Model;

/// The main loop's timing over a competition.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct McuReport {
    /// Main-loop passes that did work.
    pub passes: u32,
    /// The longest of them, from its start to its release, ms.
    pub longest_pass_ms: f64,
    /// The smallest deadline margin of a release to moving motors, ms
    /// (None when every release found the motors at rest).
    pub smallest_margin_ms: Option<f64>,
    /// Times a motor ran out of motion the main loop still owed it.
    pub stalls: u32,
}

/// The main loop's state on the event clock.
pub(super) struct Mcu {
    model: Model,
    hz: f64,
    /// When the pass under way ends (the next pass runs then), ticks.
    pub busy_until: Option<u64>,
    /// When the pass under way began, ticks.
    began: u64,
    /// The work counted up to the last pass.
    work: Work,
    releases: u32,
    /// Timer interrupts each motor has taken.
    timer_calls: [u64; 2],
    /// A release's deadline being timed: the motor, its timer interrupt
    /// at which the released motion begins, the release's tick.
    deadline: Option<(Motor, u64, u64)>,
    /// What the report says.
    pub report: McuReport,
}

impl Mcu {
    /// The main loop of a board clocked at `hz`, idle.
    pub fn new(model: &Model, hz: u64) -> Mcu {
        Mcu {
            model: model.clone(),
            hz: hz as f64,
            busy_until: None,
            began: 0,
            work: Work::default(),
            releases: 0,
            timer_calls: [0; 2],
            deadline: None,
            report: McuReport::default(),
        }
    }

    /// Whether the main loop is free to run a pass at `now`.
    pub fn free(&self, now: u64) -> bool {
        self.busy_until.is_none_or(|t| t <= now)
    }

    /// A motor's timer interrupt at `now`.
    pub fn timer_isr(&mut self, motor: Motor, now: u64) {
        self.steal(now, self.model.cycles_per_timer_isr);
        self.timer_calls[motor as usize] += 1;
        if let Some((m, at, released)) = self.deadline
            && m == motor
            && self.timer_calls[motor as usize] >= at
        {
            self.deadline = None;
            let margin = (now - released) as f64 / self.hz * 1000.0;
            let r = &mut self.report;
            r.smallest_margin_ms = Some(r.smallest_margin_ms.map_or(margin, |m| m.min(margin)));
        }
    }

    /// The IR interrupt at `now`.
    pub fn ir_isr(&mut self, now: u64) {
        self.steal(now, self.model.cycles_per_ir_isr);
    }

    /// An interrupt's cycles, taken from the pass under way.
    fn steal(&mut self, now: u64, cycles: u32) {
        if let Some(t) = &mut self.busy_until
            && *t > now
        {
            *t += cycles as u64;
        }
    }

    /// After the firmware ran a pass (or the start key's handler) at
    /// `now`: the release it made, if any, and the time its work takes.
    pub fn ran(&mut self, fw: &Firmware, now: u64) {
        let timing = fw.timing();
        self.report.stalls = timing.stalls;
        if timing.releases != self.releases {
            self.releases = timing.releases;
            let took = (now - self.began) as f64 / self.hz * 1000.0;
            self.report.longest_pass_ms = self.report.longest_pass_ms.max(took);
            self.deadline = timing
                .slack
                .map(|(m, steps)| (m, self.timer_calls[m as usize] + steps as u64, now));
        }
        let work = fw.work();
        let done = work.since(self.work);
        self.work = work;
        self.busy_until = if done.is_none() && !fw.pending() {
            None
        } else {
            self.report.passes += 1;
            self.began = now;
            Some(now + self.model.cycles(done))
        };
    }

    /// The handler picked the mouse up: no deadline is pending.
    pub fn touched(&mut self) {
        self.deadline = None;
        self.busy_until = None;
    }
}
