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

fn perp(r: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-r.y, r.x)
}

fn ground_velocity(c: &Contact, body: &Motion) -> Vector2<f64> {
    body.velocity + perp(c.offset) * body.yaw_rate
}

/// The force of a tyre whose rim moves at `rim` m/s along its rolling
/// direction, over `h` seconds; updates the brush's deflection.
pub fn tyre(c: &Contact, brush: &mut Brush, body: &Motion, rim: f64, h: f64) -> Force {
    let across = perp(c.roll);
    let world_slip = c.roll * rim - ground_velocity(c, body);
    let slip = Vector2::new(world_slip.dot(&c.roll), world_slip.dot(&across));
    brush.deflection += slip * h;
    let mut f = brush.deflection * brush.stiffness + slip * brush.damping;
    let sliding = f.norm_squared() > c.limit * c.limit;
    if sliding {
        f *= c.limit / f.norm();
        // Sliding: the bristles' spring force cannot exceed the limit
        // either; what the slip adds beyond it is slid, not stored.
        let spring = brush.deflection.norm() * brush.stiffness;
        if spring > c.limit {
            brush.deflection *= c.limit / spring;
        }
    }
    Force {
        force: c.roll * f.x + across * f.y,
        slip: if sliding { slip.norm() } else { 0.0 },
        sliding,
    }
}

/// The force of a skid sliding on the floor.
pub fn skid(c: &Contact, body: &Motion) -> Vector2<f64> {
    let v = ground_velocity(c, body);
    let speed = v.norm();
    if speed == 0.0 {
        return Vector2::zeros();
    }
    -v * (c.limit / speed.max(SKID_REST_M_S))
}

/// Applies a force at a contact to the body's motion over `h` seconds.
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
            f = tyre(&c, &mut b, &rest(), 0.1, 1e-4);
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
