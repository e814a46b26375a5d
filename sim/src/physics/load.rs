//! Weight transfer: the normal loads on the wheels and skids of a rigid
//! mouse without suspension, from its acceleration.
//!
//! The mouse stands on its two wheels (on the axle line, `track` apart)
//! and on one skid at a time: the front one when the pitch moment about
//! the axle is nose-down, the back one when it is nose-up. With the centre
//! of mass `x_c` ahead of the axle at height `h`, forward acceleration `a`
//! and lateral (leftward) acceleration `a_y`, d'Alembert's inertial force
//! `−m·a` at the centre of mass gives, about the tyres' contact line:
//!
//! - pitch: `N_skid · x_skid = m·(g·x_c − a·h)` (the front skid when the
//!   right side is positive, else the back one); the wheels carry the rest
//!   of `m·g`;
//! - roll: `N_right − N_left = 2·m·a_y·h / track` (the skids sit on the
//!   centreline and carry no roll moment).
//!
//! A load that would go negative is zero: the mouse then tips onto its
//! skid or its outer wheel, which no run of the twin should come near.

use crate::robot::{G, Robot};

/// The normal loads, N.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loads {
    /// Left and right wheel.
    pub wheels: [f64; 2],
    /// The skids, in the robot file's order.
    pub skids: [f64; 2],
}

/// The geometry that shares the weight.
#[derive(Clone, Debug)]
pub struct Support {
    mass: f64,
    com_ahead: f64,
    com_height: f64,
    track: f64,
    /// The skid that carries a nose-down moment and the one that carries
    /// a nose-up moment: index in the robot file and distance ahead of
    /// the axle, m (the farthest of each sign, of the first two).
    tips: [Option<(usize, f64)>; 2],
}

impl Support {
    /// The support of a robot file's body.
    pub fn new(robot: &Robot) -> Support {
        Support {
            mass: robot.mass_kg,
            com_ahead: robot.com_ahead_mm / 1000.0,
            com_height: robot.com_height_mm / 1000.0,
            track: robot.track_mm / 1000.0,
            tips: tips(robot.skids_mm.iter().take(2).map(|s| s.0 / 1000.0)),
        }
    }

    /// The loads under a forward acceleration `forward` and a leftward
    /// acceleration `lateral` of the centre of mass, m/s².
    pub fn loads(&self, forward: f64, lateral: f64) -> Loads {
        let weight = self.mass * G;
        let moment = self.mass * (G * self.com_ahead - forward * self.com_height);
        let mut skids = [0.0; 2];
        // The skid on the side the moment tips the mouse to.
        let skid = if moment.is_sign_positive() {
            self.tips[0]
        } else {
            self.tips[1]
        };
        if let Some((k, x)) = skid {
            skids[k] = (moment / x).clamp(0.0, weight);
        }
        let on_wheels = weight - skids[0] - skids[1];
        let shift = self.mass * lateral * self.com_height / self.track;
        let left = (on_wheels / 2.0 - shift).clamp(0.0, on_wheels);
        Loads {
            wheels: [left, on_wheels - left],
            skids,
        }
    }
}

/// Of skids `ahead` of the axle (m), the farthest ahead and the farthest
/// behind, with their indices.
fn tips(ahead: impl Iterator<Item = f64> + Clone) -> [Option<(usize, f64)>; 2] {
    let farthest = |sign: f64| {
        ahead
            .clone()
            .enumerate()
            .filter(|&(_, x)| x != 0.0 && x.signum() == sign)
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
    };
    [farthest(1.0), farthest(-1.0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn support() -> Support {
        Support {
            mass: 0.4,
            com_ahead: 0.002,
            com_height: 0.022,
            track: 0.072,
            tips: tips([0.045, -0.040].into_iter()),
        }
    }

    #[test]
    fn at_rest_the_front_skid_carries_the_centre_of_mass_offset() {
        let l = support().loads(0.0, 0.0);
        let w = 0.4 * G;
        assert!((l.skids[0] - w * 2.0 / 45.0).abs() < 1e-12);
        assert_eq!(l.skids[1], 0.0);
        assert!((l.wheels[0] - l.wheels[1]).abs() < 1e-12);
        assert!((l.wheels[0] + l.wheels[1] + l.skids[0] - w).abs() < 1e-12);
    }

    #[test]
    fn accelerating_tips_the_load_back_and_braking_forward() {
        let s = support();
        // a·h = g·x_c at a = g/11: the turning point between the skids.
        let a = 3.0;
        let l = s.loads(a, 0.0);
        assert_eq!(l.skids[0], 0.0);
        assert!((l.skids[1] - 0.4 * (a * 0.022 - G * 0.002) / 0.040).abs() < 1e-12);
        let b = s.loads(-3.0, 0.0);
        assert!((b.skids[0] - 0.4 * (G * 0.002 + 3.0 * 0.022) / 0.045).abs() < 1e-12);
        assert!(b.wheels[0] < s.loads(0.0, 0.0).wheels[0]);
    }

    #[test]
    fn a_left_turn_loads_the_right_wheel() {
        let l = support().loads(0.0, 2.0);
        let shift = 0.4 * 2.0 * 0.022 / 0.072;
        assert!((l.wheels[1] - l.wheels[0] - 2.0 * shift).abs() < 1e-12);
    }
}
