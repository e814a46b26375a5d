//! The faults a scene injects, at work on the board's side: what the IR receivers
//! report, which step pulses the motor drivers deliver, and how well the
//! floor grips. The firmware sees only their effects, as it would on a
//! real board.
//!
//! The faults draw from their own random stream (seeded from the scene's
//! seed), so that a scene without faults runs exactly as before, and the
//! same scene and seed give the same faults.

use mousetwin_files::fault::{Faults, motors, sensor_index};

use firmware_core::Motor;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Exp};
use serde::Serialize;

use crate::physics::ir::Reading;
use crate::robot::Robot;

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
