//! The five IR sensors: a parry ray cast per emitter against the walls and
//! posts, a noisy judged distance (thesis table 4.1), and whether the
//! digital receiver detects at the one setting its LED burst at (a bit of
//! table 4.2's code).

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
    /// The setting the LED burst at.
    pub setting: u8,
    /// The receiver's output: bit `setting` set when it detected.
    pub code: u8,
}

impl Reading {
    /// Whether the receiver detected.
    pub fn detected(&self) -> bool {
        self.code != 0
    }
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

    /// One burst of all five sensors from `pose`, each at its setting
    /// (a setting the receiver does not have never detects).
    pub fn sample(
        &self,
        world: &World,
        pose: Pose,
        settings: [u8; 5],
        rng: &mut impl Rng,
    ) -> [Reading; 5] {
        let mut out = [Reading::default(); 5];
        let beams = self.emitters.iter().zip(&mut out).zip(self.beams(pose));
        for (((e, r), (from, dir, range)), setting) in beams.zip(settings) {
            let angle = pose.heading + e.angle;
            let hit = world.ray(from, dir, range);
            let threshold = e.thresholds.get(setting as usize);
            let detected = match (hit, threshold) {
                (Some(d), Some(&t)) => d + self.noise.sample(rng) <= t,
                _ => false,
            };
            *r = Reading {
                from,
                angle,
                hit,
                range: e.range,
                setting,
                code: (detected as u8) << setting,
            };
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::physics::world::cell_pose;

    #[test]
    fn a_receiver_reports_only_the_level_its_led_burst_at() {
        let loaded = crate::scene::builtin();
        let mut robot = loaded.robot.clone();
        robot.ir.noise_mm = 0.0;
        let file = &loaded.maze;
        let mut pose = cell_pose(file.start, file.start_heading());
        // 20 mm right of the centre line: U1 sees the left wall 79 mm off,
        // between its near (67 mm) and far (110 mm) levels; U5 the right
        // one 39 mm off, inside both.
        (pose.x, pose.y) = pose.apply((0.0, -0.020));
        let world = World::new(Some(file), &robot, pose, 1e-3);
        let ir = IrSensors::new(&robot.ir, 0.0);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let far = ir.sample(&world, pose, [0; 5], &mut rng);
        let near = ir.sample(&world, pose, [1, 0, 1, 0, 1], &mut rng);
        assert_eq!((far[0].code, near[0].code), (0b01, 0b00));
        assert_eq!((far[4].code, near[4].code), (0b01, 0b10));
        // A setting the receiver does not have never detects.
        let none = ir.sample(&world, pose, [7; 5], &mut rng);
        assert!(none.iter().all(|r| !r.detected()));
    }
}
