//! What the loop hands the logs: the run's events as they happen, and
//! every 10 ms a frame, with the firmware's wall and step maps when they
//! have changed. With no log asked for, nothing is built.

use firmware_core::{Firmware, Maze, StepMap};

use super::board::SimBoard;
use crate::log::record::{Event, Frame, Recorder};
use crate::physics::ir::Reading;
use crate::physics::mouse::StepSample;
use crate::physics::world::{Pose, cell_pose};

/// The events since the last frame (kept only when the run is logged).
pub(super) struct Events {
    on: bool,
    list: Vec<(f64, Event)>,
}

impl Events {
    /// Events kept when `on` (the run is logged), else dropped.
    pub fn new(on: bool) -> Events {
        Events {
            on,
            list: Vec::new(),
        }
    }

    /// Whether the run is logged.
    pub fn on(&self) -> bool {
        self.on
    }

    /// Keeps `event` at `t_s`, if the run is logged.
    pub fn push(&mut self, t_s: f64, event: Event) {
        if self.on {
            self.list.push((t_s, event));
        }
    }

    /// Hands every event kept to `recorder`.
    fn send(&self, recorder: &mut dyn Recorder) {
        for (at, e) in &self.list {
            recorder.event(*at, e);
        }
    }

    /// Hands the events kept to every recorder and forgets them.
    pub fn flush(&mut self, recorders: &mut [&mut dyn Recorder]) {
        for r in recorders.iter_mut() {
            self.send(&mut **r);
        }
        self.list.clear();
    }
}

/// What the logs were last sent, so that the maps go only when they change.
#[derive(Default)]
pub(super) struct Logger {
    walls: Option<Maze>,
    steps: Option<StepMap>,
    lost: u64,
}

/// One 10 ms frame's inputs.
pub(super) struct FrameIn<'s> {
    /// Simulated time, s.
    pub t_s: f64,
    /// The true pose.
    pub pose: Pose,
    /// The physics step's sample (slip, forward acceleration).
    pub sample: &'s StepSample,
    /// The 10 ms mean lateral acceleration over μ·g.
    pub lateral_mu_g: f64,
    /// The 10 ms mean forward acceleration over μ·g.
    pub forward_mu_g: f64,
    /// μ·g, m/s².
    pub mu_g: f64,
    /// The last IR readings.
    pub ir: [Reading; 5],
}

impl Logger {
    /// Sends a frame, the maps that changed and the events to the logs.
    pub fn frame(
        &mut self,
        input: FrameIn,
        fw: &Firmware,
        board: &SimBoard,
        recorders: &mut [&mut dyn Recorder],
        events: &mut Events,
    ) {
        let t = input.t_s;
        let brain = fw.brain();
        let mut wheels = board.mouse.wheels();
        for (w, slip) in wheels.iter_mut().zip(input.sample.slip) {
            w.slip_m_s = slip;
        }
        let frame = Frame {
            t_s: t,
            pose: input.pose,
            believed: cell_pose(brain.position(), brain.heading()),
            wheels,
            lateral_mu_g: input.lateral_mu_g,
            forward_mu_g: input.forward_mu_g,
            raw_mu_g: (
                input.sample.lateral.abs() / input.mu_g,
                input.sample.forward / input.mu_g,
            ),
            ir: input.ir,
        };
        let lost = board.mouse.lost_steps();
        if lost > self.lost {
            events.push(t, Event::LostSteps(lost - self.lost));
            self.lost = lost;
        }
        let walls_changed = self.walls.as_ref() != Some(brain.maze());
        let steps_changed = self.steps.as_ref() != Some(brain.step_map());
        for r in recorders.iter_mut() {
            r.frame(&frame);
            if walls_changed {
                r.walls(t, brain.maze());
            }
            if steps_changed {
                r.steps(t, brain.maze(), brain.step_map());
            }
            events.send(&mut **r);
        }
        events.list.clear();
        if walls_changed {
            self.walls = Some(brain.maze().clone());
        }
        if steps_changed {
            self.steps = Some(brain.step_map().clone());
        }
    }
}
