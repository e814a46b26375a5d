//! The two motors: each timer interrupt steps its motor and, when its leg
//! ends, starts the motor on its next leg from the queue.

use super::RunState;
use super::moves::Place;
use super::sensing::Episode;
use super::{DECISION_US_PER_CELL, Firmware, LOOKAHEAD};
use crate::board::Board;
use crate::brain::Outcome;
use crate::motion::accel::AccelTable;
use crate::motion::motor::{Motor, Profile};
use crate::motion::queue::{Segment, Straight};

impl<'t> Firmware<'t> {
    /// A motor's timer compare match: issue its step, program the next.
    pub fn on_timer<B: Board>(&mut self, motor: Motor, hw: &mut B) {
        let m = motor as usize;
        let (tick, next) = self.drives[m].tick(self.table_of(m));
        if let Some(forward) = tick.pulse {
            hw.pulse(motor, forward);
            if motor == Motor::Left {
                self.odometer = self.odometer.wrapping_add(1);
            }
        }
        if motor == Motor::Left {
            self.since_correction = self.since_correction.saturating_add(1);
        }
        // The wheel with the longer leg times the decision.
        let times = self.current[m].is_some_and(|seg| {
            let reference = if seg.legs[0].steps >= seg.legs[1].steps {
                0
            } else {
                1
            };
            seg.decide && m == reference
        });
        if times && self.drives[m].remaining() <= self.lookahead() {
            if let Some(seg) = &mut self.current[m] {
                seg.decide = false;
            }
            self.decide_now = true;
        }
        if tick.leg_done {
            self.current[m] = None;
            self.begin_next(motor, hw);
        } else {
            hw.arm(motor, next);
        }
    }

    /// Steps before a cell edge at which a straight's decision is taken:
    /// [`LOOKAHEAD`], and in the search at least the maze's
    /// [`DECISION_US_PER_CELL`] at its straights' speed. Worked out at each
    /// step of a leg whose decision is still to come (two multiplications
    /// and the M3's hardware division), as the RAM has no room to keep it.
    fn lookahead(&self) -> u32 {
        if self.fast_table {
            return LOOKAHEAD;
        }
        let maze = self.brain.maze();
        let us = (maze.width() * maze.height()) as u32 * DECISION_US_PER_CELL;
        // Under 2³² up to 4000 steps/s on 32 × 32: the M3's own division.
        let steps = self.cfg.search_speed.saturating_mul(us).div_ceil(1_000_000);
        LOOKAHEAD.max(steps)
    }

    /// Stops both motors and forgets the motion queued.
    pub(super) fn halt<B: Board>(&mut self, hw: &mut B) {
        for motor in [Motor::Left, Motor::Right] {
            self.drives[motor as usize].halt();
            hw.arm(motor, None);
        }
        self.current = [None; 2];
        self.queue.clear();
        self.decide_now = false;
        self.next_move = None;
        self.pending = None;
        self.place = Place::Centre;
        self.residual_nm = 0;
        self.fast_table = false;
        // Halted for the start key: a heading measured before is not the
        // one the handler set the mouse down with.
        self.faces = [None; 2];
        self.heading_owed = 0;
        self.episode = Episode::default();
    }

    pub(super) fn table(&self) -> &'t AccelTable {
        if self.fast_table {
            &self.tables.fast
        } else {
            &self.tables.search
        }
    }

    /// The table the run's clothoid turns part their wheels along.
    pub(super) fn turn_table(&self) -> &'t AccelTable {
        if self.fast_table {
            &self.tables.fast_turn
        } else {
            &self.tables.search_turn
        }
    }

    /// The table motor `m`'s leg is timed on.
    pub(super) fn table_of(&self, m: usize) -> &'t AccelTable {
        if self.drives[m].turning() {
            self.turn_table()
        } else {
            self.table()
        }
    }

    /// Queues `seg`. A move that does not fit is a fault of the firmware,
    /// never motion dropped unseen: the run ends with
    /// [`Outcome::QueueFull`], and the motion already queued runs out.
    pub(super) fn push(&mut self, seg: Segment) {
        if self.queue.push(seg).is_err() {
            self.outcome = Some(Outcome::QueueFull);
            self.state = RunState::Done;
        }
    }

    /// Starts the next queued leg of `motor`, or stops it.
    pub(super) fn begin_next<B: Board>(&mut self, motor: Motor, hw: &mut B) {
        let m = motor as usize;
        // A change still being confirmed belongs to the segment it was seen in.
        self.pending = None;
        self.faces = [None; 2];
        self.front_fixed = false;
        self.fixed_at = None;
        match self.queue.take(m) {
            Some(seg) => {
                if seg.is(Straight::Stop) {
                    self.aligned = false;
                }
                if !seg.is(Straight::LeadIn) {
                    self.edge_seen = 0;
                }
                self.steered = 0;
                self.current[m] = Some(seg);
                if seg.straight.is_none() {
                    // A posture correction belongs to the straight it was for.
                    self.drives[m].cancel_correction();
                    self.episode = Episode::default();
                }
                // The thesis' inner wheel holds its turn's speed: the
                // outer wheel's.
                let turn = match (seg.legs[m].profile, seg.legs[1 - m].profile) {
                    (Profile::Scaled { .. }, Profile::Ramp { top, .. }) => top,
                    _ => self.cruise().1,
                };
                let table = if seg.legs[m].profile.on_turn_table() {
                    self.turn_table()
                } else {
                    self.table()
                };
                let counts = self.drives[m].begin(seg.legs[m], table, turn);
                hw.arm(motor, Some(counts));
            }
            None => {
                // A motor at speed that runs dry stops dead.
                let owed = self.queue.held() || self.decide_now;
                if owed && self.drives[m].moving() && !self.stalled {
                    self.stalled = true;
                    self.timing.stalls = self.timing.stalls.saturating_add(1);
                }
                self.drives[m].halt();
                hw.arm(motor, None);
            }
        }
    }

    /// Releases the motion decided to the motors, noting how close to the
    /// end of their motion they were.
    pub(super) fn release<B: Board>(&mut self, hw: &mut B) {
        let slack = [Motor::Left, Motor::Right]
            .into_iter()
            .filter(|&m| self.current[m as usize].is_some() && self.queue.dry(m as usize))
            .map(|m| (m, self.drives[m as usize].remaining()))
            .min_by_key(|&(_, steps)| steps);
        self.queue.release();
        self.stalled = false;
        self.timing.releases = self.timing.releases.wrapping_add(1);
        self.timing.slack = slack;
        self.kick(hw);
    }

    /// Starts idle motors on queued legs.
    pub(super) fn kick<B: Board>(&mut self, hw: &mut B) {
        for motor in [Motor::Left, Motor::Right] {
            if self.current[motor as usize].is_none() && self.drives[motor as usize].leg().is_none()
            {
                self.begin_next(motor, hw);
            }
        }
    }

    pub(super) fn both(&self, f: impl Fn(&Segment) -> bool) -> bool {
        self.current.iter().all(|s| s.as_ref().is_some_and(&f))
    }
}
