//! Faults a scene injects on the board's side: what the IR receivers
//! report, which step pulses the motor drivers deliver, and how well the
//! floor grips. The firmware sees only their effects, as it would on a
//! real board.
//!
//! The faults draw from their own random stream (seeded from the scene's
//! seed), so that a scene without faults runs exactly as before, and the
//! same scene and seed give the same faults.

use std::path::Path;

use firmware_core::Motor;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Exp};
use serde::{Deserialize, Serialize};

use crate::ir::Reading;
use crate::robot::Robot;
use crate::ron_file::RonError;

/// The faults of a scene (all off by default).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Faults {
    /// Receiver noise added to the robot's own, mm RMS (the two add in
    /// quadrature).
    pub ir_noise_mm: f64,
    /// Chance (0 to 1) that one sensor's sample is lost: the receiver
    /// reports no wall.
    pub ir_dropout: f64,
    /// Receivers stuck from a time on.
    pub stuck: Vec<Stuck>,
    /// False walls seen for a moment.
    pub glints: Option<Glints>,
    /// Step pulses a motor driver drops (the wheel does not turn for them).
    pub dropped_steps: Vec<Dropped>,
    /// Spells of low grip (a dusty or damp patch): both tyres' friction is
    /// scaled.
    pub slippery: Vec<Slippery>,
}

/// A receiver stuck from `from_s` on.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Stuck {
    /// The sensor's name in the robot file (U1 … U5).
    pub sensor: String,
    /// Stuck on (it reports its nearest code: a wall touching it) or off
    /// (it reports nothing).
    pub on: bool,
    /// From this time on, s after the start key (0: from power-up).
    #[serde(default)]
    pub from_s: f64,
}

/// False walls: at random times (a mean of `every_s` apart) a random
/// receiver reports its nearest code for `for_ms`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Glints {
    /// Mean time between glints, s.
    pub every_s: f64,
    /// How long each lasts, ms.
    pub for_ms: f64,
}

/// `steps` pulses to `motor` dropped from `at_s` on.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Dropped {
    /// When the driver starts dropping, s after the start key.
    pub at_s: f64,
    /// "left", "right" or "both".
    pub motor: String,
    /// Pulses dropped (on each motor named).
    pub steps: u32,
}

/// The tyres grip `grip` of their μ for `for_s` from `from_s`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Slippery {
    /// Start, s after the start key.
    pub from_s: f64,
    /// Duration, s.
    pub for_s: f64,
    /// Fraction of the tyres' μ left (0 to 1).
    pub grip: f64,
}

impl Faults {
    /// Checks the values against the robot the scene runs (`path` and
    /// `text`: the scene file, for the errors).
    pub fn check(&self, path: &Path, text: &str, robot: &Robot) -> Result<(), RonError> {
        let field = |f: &'static str, e: &str| Err(RonError::field(path, text, f, e.into()));
        let time = |t: f64| t.is_finite() && t >= 0.0;
        if !(self.ir_noise_mm.is_finite() && (0.0..=100.0).contains(&self.ir_noise_mm)) {
            return field("ir_noise_mm", "0 to 100 mm");
        }
        if !(0.0..=1.0).contains(&self.ir_dropout) {
            return field("ir_dropout", "a chance from 0 to 1");
        }
        for s in &self.stuck {
            if sensor_index(robot, &s.sensor).is_none() {
                let names: Vec<_> = robot.ir.sensors.iter().map(|s| s.name.as_str()).collect();
                return Err(RonError::field(
                    path,
                    text,
                    "sensor",
                    format!("one of the robot's sensors: {}", names.join(", ")),
                ));
            }
            if !time(s.from_s) {
                return field("from_s", "a time of 0 s or more");
            }
        }
        if let Some(g) = &self.glints
            && !(g.every_s.is_finite()
                && g.every_s >= 0.01
                && g.for_ms.is_finite()
                && g.for_ms > 0.0
                && g.for_ms <= 1000.0)
        {
            return field(
                "glints",
                "every_s of 0.01 s or more and for_ms from 0 to 1000 ms",
            );
        }
        for d in &self.dropped_steps {
            if motors(&d.motor).is_none() {
                return field("motor", "\"left\", \"right\" or \"both\"");
            }
            if !time(d.at_s) {
                return field("at_s", "a time of 0 s or more");
            }
        }
        for s in &self.slippery {
            if !(time(s.from_s) && time(s.for_s)) {
                return field("slippery", "from_s and for_s of 0 s or more");
            }
            if !(0.0..=1.0).contains(&s.grip) {
                return field("grip", "a fraction of μ from 0 to 1");
            }
        }
        Ok(())
    }
}

fn sensor_index(robot: &Robot, name: &str) -> Option<usize> {
    robot.ir.sensors.iter().position(|s| s.name == name)
}

/// Which motors a [`Dropped`] names: left, right.
fn motors(name: &str) -> Option<[bool; 2]> {
    match name {
        "left" => Some([true, false]),
        "right" => Some([false, true]),
        "both" => Some([true, true]),
        _ => None,
    }
}

/// The nearest code a receiver can report: every threshold met.
fn nearest_code(thresholds: usize) -> u8 {
    ((1u16 << thresholds) - 1) as u8
}

/// A scene's faults at work on the board.
pub struct Injector {
    faults: Faults,
    rng: ChaCha8Rng,
    nearest: [u8; 5],
    names: Vec<String>,
    stuck: Vec<(usize, bool, f64)>,
    /// The current glint (sensor, until s) and when the next one begins.
    glint: Option<(usize, f64)>,
    next_glint_s: f64,
    /// Pulses each motor's driver still drops, and the next drop to arm.
    owed: [u32; 2],
    next_drop: usize,
    /// What was injected, for the report.
    counts: Injected,
}

/// What a run's faults did.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Injected {
    /// Sensor samples lost.
    pub dropouts: u64,
    /// Glints begun.
    pub glints: u64,
    /// Step pulses dropped by the drivers.
    pub dropped_steps: u64,
    /// Samples a stuck receiver replaced.
    pub stuck_samples: u64,
}

impl Injector {
    /// The faults of a checked scene for `robot`, drawing from `seed`.
    pub fn new(faults: &Faults, robot: &Robot, seed: u64) -> Injector {
        let mut nearest = [0; 5];
        for (n, s) in nearest.iter_mut().zip(&robot.ir.sensors) {
            *n = nearest_code(s.thresholds_mm.len());
        }
        let mut dropped = faults.dropped_steps.clone();
        dropped.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6661_756c_7473);
        let next_glint_s = faults
            .glints
            .as_ref()
            .map_or(f64::INFINITY, |g| exponential(&mut rng, g.every_s));
        Injector {
            stuck: faults
                .stuck
                .iter()
                .filter_map(|s| Some((sensor_index(robot, &s.sensor)?, s.on, s.from_s)))
                .collect(),
            faults: Faults {
                dropped_steps: dropped,
                ..faults.clone()
            },
            rng,
            nearest,
            names: robot.ir.sensors.iter().map(|s| s.name.clone()).collect(),
            glint: None,
            next_glint_s,
            owed: [0; 2],
            next_drop: 0,
            counts: Injected::default(),
        }
    }

    /// The receivers' codes at `t_s` (s after the start key; 0 before it)
    /// as the faults change them. Returns a description of each
    /// fault that begins now, for the logs.
    pub fn corrupt(&mut self, t_s: f64, readings: &mut [Reading; 5]) -> Vec<String> {
        let mut begun = Vec::new();
        if self.faults.ir_dropout > 0.0 {
            for r in readings.iter_mut() {
                if self.rng.random_bool(self.faults.ir_dropout) {
                    r.code = 0;
                    self.counts.dropouts += 1;
                }
            }
        }
        if let Some(g) = &self.faults.glints {
            if self.glint.is_some_and(|(_, until)| t_s >= until) {
                self.glint = None;
            }
            while t_s >= self.next_glint_s {
                let sensor = self.rng.random_range(0..5);
                self.glint = Some((sensor, self.next_glint_s + g.for_ms / 1000.0));
                self.next_glint_s += exponential(&mut self.rng, g.every_s);
                self.counts.glints += 1;
                begun.push(format!(
                    "glint: {} sees a wall for {} ms",
                    self.names[sensor], g.for_ms
                ));
            }
            if let Some((sensor, _)) = self.glint {
                readings[sensor].code = self.nearest[sensor];
            }
        }
        for &(sensor, on, from_s) in &self.stuck {
            if t_s >= from_s {
                readings[sensor].code = if on { self.nearest[sensor] } else { 0 };
                self.counts.stuck_samples += 1;
            }
        }
        begun
    }

    /// Whether the driver of `motor` drops a pulse issued at `t_s`.
    pub fn drops(&mut self, motor: Motor, t_s: f64) -> bool {
        while let Some(d) = self.faults.dropped_steps.get(self.next_drop)
            && t_s >= d.at_s
        {
            for (owed, on) in self
                .owed
                .iter_mut()
                .zip(motors(&d.motor).unwrap_or_default())
            {
                if on {
                    *owed += d.steps;
                }
            }
            self.next_drop += 1;
        }
        let owed = &mut self.owed[motor as usize];
        if *owed == 0 {
            return false;
        }
        *owed -= 1;
        self.counts.dropped_steps += 1;
        true
    }

    /// The fraction of the tyres' μ at `t_s`.
    pub fn grip(&self, t_s: f64) -> f64 {
        self.faults
            .slippery
            .iter()
            .filter(|s| t_s >= s.from_s && t_s < s.from_s + s.for_s)
            .map(|s| s.grip)
            .fold(1.0, f64::min)
    }

    /// What was injected so far.
    pub fn injected(&self) -> &Injected {
        &self.counts
    }
}

/// An exponentially distributed interval of mean `mean_s` (checked ≥ 0.01 s).
fn exponential(rng: &mut ChaCha8Rng, mean_s: f64) -> f64 {
    Exp::new(1.0 / mean_s).map_or(f64::INFINITY, |e| e.sample(rng))
}
