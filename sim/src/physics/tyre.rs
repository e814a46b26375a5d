//! Friction at the tyre and skid contacts.
//!
//! A tyre's contact patch is a brush: its bristles stick to the floor and
//! deflect elastically (stiffness `k`, damping `c`) with the slip between
//! the rim and the ground under it, in both directions, until their force
//! reaches the friction circle `|F| = μ·N`; beyond it the patch slides
//! with the full friction force against the slip. Sticking, the mouse
//! follows its wheels exactly (the deflection is constant in a steady turn,
//! so the kinematic radius holds); sliding, it does not. The skids slide
//! with Coulomb friction (regularised below 1 mm/s so that a mouse at rest
//! stays at rest).

use nalgebra::Vector2;

/// Below this speed a skid's friction grows linearly from zero, m/s.
const SKID_REST_M_S: f64 = 1e-3;

/// One contact with the floor.
#[derive(Clone, Copy, Debug)]
pub struct Contact {
    /// From the centre of mass to the contact point, world frame, m.
    pub offset: Vector2<f64>,
    /// Rolling direction (unit vector, world frame).
    pub roll: Vector2<f64>,
    /// Friction limit, N (μ·N).
    pub limit: f64,
}

/// The body's velocity, which the contacts change.
#[derive(Clone, Copy, Debug)]
pub struct Motion {
    /// Velocity of the centre of mass, m/s.
    pub velocity: Vector2<f64>,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
}

/// A tyre's brush: stiffness, damping, and its deflection.
#[derive(Clone, Copy, Debug, Default)]
pub struct Brush {
    /// Shear stiffness of the contact patch, N/m.
    pub stiffness: f64,
    /// Shear damping of the contact patch, N·s/m.
    pub damping: f64,
    /// Deflection of the patch, wheel frame (along, across the rolling
    /// direction), m.
    pub deflection: Vector2<f64>,
}

/// What a contact did over one sub-step.
#[derive(Clone, Copy, Debug, Default)]
pub struct Force {
    /// Force on the body, world frame, N.
    pub force: Vector2<f64>,
    /// Slip speed (rim minus ground) of a sliding patch, m/s (0 while it
    /// sticks).
    pub slip: f64,
    /// Whether the patch slid (its force at the friction limit).
    pub sliding: bool,
}

#[inline]
fn perp(r: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-r.y, r.x)
}

#[inline]
fn ground_velocity(c: &Contact, body: &Motion) -> Vector2<f64> {
    body.velocity + perp(c.offset) * body.yaw_rate
}

/// A wheel's rim: its rotor as the tyre sees it over one sub-step.
#[derive(Clone, Copy, Debug)]
pub struct Rim {
    /// Wheel radius, m.
    pub radius: f64,
    /// Rotor plus wheel inertia, kg·m².
    pub inertia: f64,
    /// The motor's back-EMF damping, N·m·s/rad.
    pub damping: f64,
    /// Rotor speed at the sub-step's start, rad/s.
    pub speed: f64,
    /// The motor's drive, N·m: its torque is `drive − damping·ω`.
    pub drive: f64,
}

/// One sub-step of `h` seconds of a wheel: the rotor driven by its motor
/// and held back by its tyre, the brush's deflection updated. Gives the
/// rotor's speed at the step's end (rad/s) and the tyre's force.
///
/// At the rim the rotor weighs `J/r²` = 8 g against the body's 400 g, and
/// the motor's back-EMF damping and the brush's damping act on it at
/// 2 000 and 575 per second: stepped explicitly (each force from the
/// speed the sub-step starts with) these lag by a sub-step and pump the
/// body's yaw mode, whose damping ratio then falls with the sub-step
/// (docs/physics.md, "Sub-steps"). So the rotor's speed is solved
/// implicitly: the damping and the brush's force along the rim are taken
/// at the speed the sub-step ends with (backward Euler in the speed; the
/// angle follows with that speed). A sliding patch pushes with its
/// friction limit, in the direction the sticking solution's force had.
#[inline]
pub fn wheel(c: &Contact, brush: &mut Brush, body: &Motion, rotor: Rim, h: f64) -> (f64, Force) {
    let across = perp(c.roll);
    let ground = ground_velocity(c, body);
    let (along, side) = (ground.dot(&c.roll), ground.dot(&across));
    let (k, d, r) = (brush.stiffness, brush.damping, rotor.radius);
    let (drive, damping) = (rotor.drive, rotor.damping);
    let a = h / rotor.inertia;
    // Sticking: the rim's slip s = r·ω' − along moves the brush by s·h
    // and pushes back with k·(deflection + s·h) + d·s.
    let kd = k * h + d;
    let stick = (rotor.speed + a * (drive - r * (k * brush.deflection.x - kd * along)))
        / (1.0 + a * (damping + r * r * kd));
    let slip = Vector2::new(r * stick - along, -side);
    let deflection = brush.deflection + slip * h;
    let f = deflection * k + slip * d;
    let (speed, f, slip) = if f.norm_squared() <= c.limit * c.limit {
        brush.deflection = deflection;
        (stick, f, None)
    } else {
        // Sliding: the limit pushes on the rim; the rotor follows the drive.
        let f = f * (c.limit / f.norm());
        let speed = (rotor.speed + a * (drive - r * f.x)) / (1.0 + a * damping);
        let slip = Vector2::new(r * speed - along, -side);
        brush.deflection += slip * h;
        // The bristles' spring force cannot exceed the limit either; what
        // the slip adds beyond it is slid, not stored.
        let spring = brush.deflection.norm() * k;
        if spring > c.limit {
            brush.deflection *= c.limit / spring;
        }
        (speed, f, Some(slip.norm()))
    };
    let force = Force {
        force: c.roll * f.x + across * f.y,
        slip: slip.unwrap_or(0.0),
        sliding: slip.is_some(),
    };
    (speed, force)
}

/// The force of a skid sliding on the floor.
#[inline]
pub fn skid(c: &Contact, body: &Motion) -> Vector2<f64> {
    let v = ground_velocity(c, body);
    let speed = v.norm();
    if speed == 0.0 {
        return Vector2::zeros();
    }
    -v * (c.limit / speed.max(SKID_REST_M_S))
}

/// Applies a force at a contact to the body's motion over `h` seconds.
#[inline]
pub fn push(
    c: &Contact,
    body: &mut Motion,
    force: Vector2<f64>,
    h: f64,
    inv_mass: f64,
    inv_inertia: f64,
) {
    body.velocity += force * (h * inv_mass);
    body.yaw_rate += perp(c.offset).dot(&force) * h * inv_inertia;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(limit: f64) -> Contact {
        Contact {
            offset: Vector2::new(0.0, 0.036),
            roll: Vector2::new(1.0, 0.0),
            limit,
        }
    }

    fn rest() -> Motion {
        Motion {
            velocity: Vector2::zeros(),
            yaw_rate: 0.0,
        }
    }

    #[test]
    fn a_rim_turning_over_a_still_floor_deflects_the_brush_then_slides() {
        let c = contact(1.3);
        let mut b = Brush {
            stiffness: 3600.0,
            damping: 0.0,
            deflection: Vector2::zeros(),
        };
        // 0.1 m/s of slip: the force grows by 3600·0.1·h per step.
        let mut f = Force::default();
        for i in 0..100 {
            // A rotor too heavy for the tyre to slow: the rim keeps 0.1 m/s.
            let rotor = Rim {
                radius: 1.0,
                inertia: f64::INFINITY,
                damping: 0.0,
                speed: 0.1,
                drive: 0.0,
            };
            f = wheel(&c, &mut b, &rest(), rotor, 1e-4).1;
            let expected = 3600.0 * 0.1 * 1e-4 * (i + 1) as f64;
            if expected < 1.3 {
                assert!(!f.sliding && (f.force.x - expected).abs() < 1e-9);
            }
        }
        assert!(f.sliding && (f.force.norm() - 1.3).abs() < 1e-12);
    }

    #[test]
    fn a_skid_opposes_its_motion_with_its_full_friction() {
        let c = contact(0.1);
        let body = Motion {
            velocity: Vector2::new(0.3, 0.0),
            yaw_rate: 0.0,
        };
        let f = skid(&c, &body);
        assert!((f.x + 0.1).abs() < 1e-12 && f.y.abs() < 1e-12);
    }
}
