//! The judge: timing and scoring from the true pose, as the contest's
//! judges do it (leaving the start cell, entering a goal cell), turns
//! counted, wall contacts and crashes, stalls, and when the mouse is at
//! rest. A touch by the handler resets what the judge is watching.

use std::collections::VecDeque;

use firmware_core::{Cell, CellSet, RunState};

use super::logger::Events;
use super::report::RunReport;
use crate::log::record::Event;
use crate::physics::world::Pose;

/// Longest the mouse may press on a wall before it counts as a crash, s.
const CRASH_CONTACT_S: f64 = 0.1;
/// Longest the mouse may stand still while the firmware drives, s.
const STUCK_S: f64 = 3.0;
/// Below this speed (and a yaw rate that moves the chassis' corners as
/// little) the mouse is at rest, m/s.
const REST_M_S: f64 = 0.001;
/// How long the mouse must stay so slow to be at rest, s.
const REST_S: f64 = 0.05;

/// The mean of the last samples, as the judge takes an acceleration (the
/// last 10 ms of physics steps): the checks of `mousetwin validate` take
/// theirs the same way.
#[derive(Clone, Debug)]
pub struct MovingMean {
    len: usize,
    samples: VecDeque<f64>,
}

impl MovingMean {
    /// The mean of the last `len` samples (at least one).
    pub fn new(len: usize) -> MovingMean {
        MovingMean {
            len: len.max(1),
            samples: VecDeque::new(),
        }
    }

    /// Adds `x`; the mean of the last samples (all of them while there
    /// are fewer).
    pub fn push(&mut self, x: f64) -> f64 {
        self.samples.push_back(x);
        if self.samples.len() > self.len {
            self.samples.pop_front();
        }
        self.samples.iter().sum::<f64>() / self.samples.len() as f64
    }
}

/// What the judge has seen.
pub(super) struct Judge {
    start: Cell,
    goals: CellSet,
    cell: Option<Cell>,
    heading_q: i64,
    current: Option<RunReport>,
    /// The timed runs, in order.
    pub runs: Vec<RunReport>,
    lateral_window: MovingMean,
    forward_window: MovingMean,
    /// Wall contacts begun.
    pub contacts: u32,
    lost_at_start: u64,
    /// The handler's touches.
    pub touches: u32,
    touching_since: Option<f64>,
    still_since: (f64, Pose),
    still_for: Option<f64>,
    at_rest: bool,
}

/// The quarter (0..4) the heading is within 30° of, if any: a turn counts
/// once the mouse has come within 30° of its new heading.
fn quarter(heading: f64) -> Option<i64> {
    let q = heading / std::f64::consts::FRAC_PI_2;
    let r = q.round();
    ((q - r).abs() < 1.0 / 3.0).then(|| (r as i64).rem_euclid(4))
}

impl Judge {
    /// The judge of a maze from `start` to `goals`, the mouse set down at
    /// `pose`, taking accelerations as means over `window` physics steps
    /// (10 ms).
    pub fn new(start: Cell, goals: CellSet, pose: Pose, window: usize) -> Judge {
        Judge {
            start,
            goals,
            cell: Some(start),
            heading_q: quarter(pose.heading).unwrap_or(0),
            current: None,
            runs: Vec::new(),
            lateral_window: MovingMean::new(window),
            forward_window: MovingMean::new(window),
            contacts: 0,
            lost_at_start: 0,
            touches: 0,
            touching_since: None,
            still_since: (0.0, pose),
            still_for: None,
            at_rest: false,
        }
    }

    /// The lateral acceleration over μ·g as a 10 ms mean, `lateral`
    /// (m/s²) the newest.
    pub fn lateral(&mut self, lateral: f64, mu_g: f64) -> f64 {
        self.lateral_window.push(lateral).abs() / mu_g
    }

    /// The forward acceleration over μ·g as a 10 ms mean, `forward`
    /// (m/s²) the newest; signed.
    pub fn forward(&mut self, forward: f64, mu_g: f64) -> f64 {
        self.forward_window.push(forward) / mu_g
    }

    /// Wall contacts: each one begun is counted; pressing on a wall for
    /// longer than [`CRASH_CONTACT_S`] is a crash (returned).
    pub fn contacts(
        &mut self,
        touching: bool,
        t: f64,
        p: Pose,
        state: RunState,
        events: &mut Events,
    ) -> Option<String> {
        match (touching, self.touching_since) {
            (true, None) => {
                self.touching_since = Some(t);
                events.push(t, Event::Contact);
                self.contacts += 1;
                if let Some(run) = &mut self.current {
                    run.contacts += 1;
                }
            }
            (true, Some(since)) if t - since > CRASH_CONTACT_S => {
                return Some(format!(
                    "crash: pressed on a wall for over {CRASH_CONTACT_S} s at ({:.3}, {:.3}) m, t = {t:.2} s, {}",
                    p.x,
                    p.y,
                    state.name()
                ));
            }
            (false, _) => self.touching_since = None,
            _ => {}
        }
        None
    }

    /// A stall: standing still for [`STUCK_S`] while the firmware drives.
    pub fn stall(&mut self, t: f64, p: Pose, state: RunState) -> Option<String> {
        let s = self.still_since.1;
        let moved = ((p.x - s.x).powi(2) + (p.y - s.y).powi(2)).sqrt();
        if moved > 0.005 || (p.heading - s.heading).abs() > 0.05 {
            self.still_since = (t, p);
        } else if t - self.still_since.0 > STUCK_S {
            return Some(format!(
                "stuck at ({:.3}, {:.3}) m, t = {t:.2} s, {}",
                p.x,
                p.y,
                state.name()
            ));
        }
        None
    }

    /// The cell the axle was last seen in.
    pub fn cell(&self) -> Option<Cell> {
        self.cell
    }

    /// The kind of the run under way, if one is.
    pub fn current_run(&self) -> Option<&'static str> {
        self.current.as_ref().map(|r| r.kind)
    }

    /// Whether `cell` (where the axle is now) is another cell than before.
    pub fn changed_cell(&self, cell: Option<Cell>) -> bool {
        cell != self.cell
    }

    /// The gates, when the axle has entered `cell`: leaving the start cell
    /// begins a run (in the search or a fast run), re-entering it ends one
    /// with no time, entering a goal cell times it. `lost_steps` is the
    /// motors' count so far.
    pub fn gates(
        &mut self,
        cell: Option<Cell>,
        t: f64,
        state: RunState,
        lost_steps: u64,
        events: &mut Events,
    ) {
        if self.cell == Some(self.start) && self.current.is_none() {
            let kind = match state {
                RunState::Search => Some("search"),
                RunState::FastRun => Some("fast"),
                _ => None,
            };
            if let Some(kind) = kind {
                events.push(t, Event::RunStart(kind));
            }
            self.current = kind.map(|kind| RunReport {
                kind,
                start_s: t,
                time_s: 0.0,
                cells: 0,
                turns: 0,
                score_s: 0.0,
                touched: self.touches > 0,
                contacts: 0,
                lost_steps: 0,
                peak_slip_m_s: 0.0,
                peak_lateral_mu_g: 0.0,
                bound_s: None,
                margin_bound_s: None,
                split: None,
            });
            self.lost_at_start = lost_steps;
        }
        // Back in the start cell without reaching the goal (as after a
        // touch): that run has no time.
        if cell == Some(self.start) {
            self.current = None;
        }
        if let Some(run) = &mut self.current {
            run.cells += 1;
            if cell.is_some_and(|c| self.goals.contains(c)) {
                run.time_s = t - run.start_s;
                run.lost_steps = lost_steps - self.lost_at_start;
                let bonus = if run.touched { 0.0 } else { 10.0 };
                run.score_s = run.time_s + t / 30.0 - bonus;
                events.push(t, Event::Goal(run.kind, run.time_s));
                self.runs.push(self.current.take().expect("matched above"));
            }
        }
        self.cell = cell;
    }

    /// Turns (the heading's quarter changed) and the run's peaks.
    pub fn turns(&mut self, heading: f64, slip: f64, lateral: f64) {
        let q = quarter(heading).unwrap_or(self.heading_q);
        let d = (q - self.heading_q).rem_euclid(4);
        if let Some(run) = &mut self.current {
            run.turns += d.min(4 - d) as u32;
            run.peak_slip_m_s = run.peak_slip_m_s.max(slip);
            run.peak_lateral_mu_g = run.peak_lateral_mu_g.max(lateral);
        }
        self.heading_q = q;
    }

    /// Once the firmware is done: whether the mouse has been at rest
    /// (velocity `(vx, vy)`, `yaw_rate`) for [`REST_S`].
    pub fn watch_rest(&mut self, t: f64, ((vx, vy), yaw_rate): ((f64, f64), f64)) {
        let still = vx.hypot(vy) < REST_M_S && yaw_rate.abs() < REST_M_S / 0.05;
        let since = *self.still_for.get_or_insert(t);
        if !still {
            self.still_for = None;
        }
        self.at_rest = still && t - since >= REST_S;
    }

    /// Whether the mouse came to rest after the firmware was done.
    pub fn at_rest(&self) -> bool {
        self.at_rest
    }

    /// The handler has set the mouse down at `pose` in the start cell at
    /// `t`: no run is under way, nothing presses, nothing stands still.
    pub fn touched(&mut self, t: f64, pose: Pose) {
        self.current = None;
        self.cell = Some(self.start);
        self.heading_q = quarter(pose.heading).unwrap_or(0);
        self.touching_since = None;
        self.still_since = (t, pose);
        self.at_rest = false;
        self.still_for = None;
    }
}
