//! The faults a scene can inject on the board's side (the twin's
//! `twin::injector` applies them): what they are, and their checks
//! against the robot the scene runs.

use std::path::Path;

use serde::{Deserialize, Serialize};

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

/// The index of the robot's sensor called `name`.
pub fn sensor_index(robot: &Robot, name: &str) -> Option<usize> {
    robot.ir.sensors.iter().position(|s| s.name == name)
}

/// Which motors a [`Dropped`] names: left, right.
pub fn motors(name: &str) -> Option<[bool; 2]> {
    match name {
        "left" => Some([true, false]),
        "right" => Some([false, true]),
        "both" => Some([true, true]),
        _ => None,
    }
}
