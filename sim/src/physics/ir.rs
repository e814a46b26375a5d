//! The five IR sensors: a parry ray cast per emitter against the walls and
//! posts, a noisy judged distance (thesis table 4.1), and the receiver code
//! the firmware reads (table 4.2).

use rand::Rng;
use rand_distr::{Distribution, Normal};

use crate::physics::world::{Pose, World};
use crate::robot::Ir;

/// One sensor's geometry and receiver settings, SI units.
#[derive(Clone, Debug)]
struct Emitter {
    at: (f64, f64),
    angle: f64,
    /// The beam in the body frame (cos, sin of `angle`).
    dir: (f64, f64),
    range: f64,
    thresholds: Vec<f64>,
}

/// One sensor's reading.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reading {
    /// Emitter position, world frame, m.
    pub from: (f64, f64),
    /// Beam direction, world frame, rad.
    pub angle: f64,
    /// True distance to the wall hit within range, m.
    pub hit: Option<f64>,
    /// The sensor's range, m.
    pub range: f64,
    /// The receiver code.
    pub code: u8,
}

/// The sensor set of a robot.
#[derive(Clone, Debug)]
pub struct IrSensors {
    emitters: Vec<Emitter>,
    noise: Normal<f64>,
}

impl IrSensors {
    /// The sensors of a robot file (checked: five, noise ≥ 0), with
    /// `extra_noise_mm` RMS added in quadrature (a fault).
    pub fn new(ir: &Ir, extra_noise_mm: f64) -> IrSensors {
        let noise_m = ir.noise_mm.hypot(extra_noise_mm) / 1000.0;
        IrSensors {
            emitters: ir
                .sensors
                .iter()
                .map(|s| Emitter {
                    at: (s.at_mm.0 / 1000.0, s.at_mm.1 / 1000.0),
                    angle: s.angle_deg.to_radians(),
                    dir: (
                        s.angle_deg.to_radians().cos(),
                        s.angle_deg.to_radians().sin(),
                    ),
                    range: s.range_mm / 1000.0,
                    thresholds: s.thresholds_mm.iter().map(|t| t / 1000.0).collect(),
                })
                .collect(),
            noise: Normal::new(0.0, noise_m).expect("noise checked finite and ≥ 0"),
        }
    }

    /// Each emitter's beam from `pose`: origin (m), unit direction, range
    /// (m), world frame.
    pub fn beams(&self, pose: Pose) -> impl Iterator<Item = ((f64, f64), (f64, f64), f64)> + '_ {
        let (s, c) = pose.heading.sin_cos();
        self.emitters.iter().map(move |e| {
            let from = (
                pose.x + c * e.at.0 - s * e.at.1,
                pose.y + s * e.at.0 + c * e.at.1,
            );
            let dir = (c * e.dir.0 - s * e.dir.1, s * e.dir.0 + c * e.dir.1);
            (from, dir, e.range)
        })
    }

    /// Samples all five sensors from `pose`.
    pub fn sample(&self, world: &World, pose: Pose, rng: &mut impl Rng) -> [Reading; 5] {
        let mut out = [Reading::default(); 5];
        for ((e, r), (from, dir, range)) in self.emitters.iter().zip(&mut out).zip(self.beams(pose))
        {
            let angle = pose.heading + e.angle;
            let hit = world.ray(from, dir, range);
            let mut code = 0;
            if let Some(d) = hit {
                let judged = d + self.noise.sample(rng);
                for (k, &t) in e.thresholds.iter().enumerate() {
                    if judged <= t {
                        code |= 1 << k;
                    }
                }
            }
            *r = Reading {
                from,
                angle,
                hit,
                range: e.range,
                code,
            };
        }
        out
    }
}
