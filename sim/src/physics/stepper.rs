//! A stepper motor's rotor (with its wheel) following its step pulses.
//!
//! Each pulse advances the commanded rotor angle by one full step. The
//! field pulls the rotor toward it with `T = T_po(ω)·sin(N_r·(θ_cmd − θ))`
//! (`N_r` = rotor teeth, 50 for 1.8°: one electrical cycle is four full
//! steps), `T_po(ω)` being the pull-out torque at the rotor's speed, plus a
//! viscous back-EMF damping against the field's speed. When the load angle
//! passes ±180° electrical the rotor falls back (or ahead) a whole cycle:
//! four steps are lost, and counted.

use std::f64::consts::PI;

use crate::robot::Stepper;

/// sin(x), to 1e−15: for |x| ≤ 3π/2 (the load angle within the cycle the
/// rotor is in, a step either side) the series to x¹⁹ after folding to
/// [−π/2, π/2], else libm's. In the rotor's sub-step libm's call was the
/// largest single cost (3.5 % of a default run's `perf` samples); the
/// series takes the rotor step from 307 M to 272 M instructions.
#[inline]
fn sine(x: f64) -> f64 {
    use std::f64::consts::FRAC_PI_2;
    let r = if x.abs() <= FRAC_PI_2 {
        x
    } else if x.abs() > 3.0 * FRAC_PI_2 {
        return x.sin();
    } else {
        // Exact (Sterbenz): sin(±π − x) = sin x.
        PI.copysign(x) - x
    };
    let r2 = r * r;
    // The series' coefficients ±1/n!, n = 19, 17, …, 3.
    const C: [f64; 9] = [
        -1.0 / 121_645_100_408_832_000.0,
        1.0 / 355_687_428_096_000.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 39_916_800.0,
        1.0 / 362_880.0,
        -1.0 / 5040.0,
        1.0 / 120.0,
        -1.0 / 6.0,
    ];
    let p = C[1..].iter().fold(C[0], |p, &c| p * r2 + c);
    r + r * r2 * p
}

/// The constants of one motor model.
#[derive(Clone, Debug)]
pub struct MotorModel {
    step_rad: f64,
    steps_per_rad: f64,
    teeth: f64,
    inertia: f64,
    damping: f64,
    /// The pull-out curve as segments: (upper speed, torque at the lower
    /// speed, slope), steps/s and N·m.
    pull_out: Vec<(f64, f64, f64)>,
}

impl MotorModel {
    /// The model of a robot file's motor.
    pub fn new(m: &Stepper) -> MotorModel {
        let step_rad = m.step_angle_deg.to_radians();
        MotorModel {
            step_rad,
            steps_per_rad: 1.0 / step_rad,
            teeth: PI / (2.0 * step_rad),
            inertia: m.rotor_inertia_kg_m2,
            damping: m.damping_mn_m_s / 1000.0,
            pull_out: m
                .pull_out
                .windows(2)
                .map(|w| {
                    let ((s0, t0), (s1, t1)) = (w[0], w[1]);
                    let slope = if s1 > s0 { (t1 - t0) / (s1 - s0) } else { 0.0 };
                    (s1, t0 / 1000.0 - slope * s0 / 1000.0, slope / 1000.0)
                })
                .chain(
                    m.pull_out
                        .last()
                        .map(|&(_, t)| (f64::INFINITY, t / 1000.0, 0.0)),
                )
                .collect(),
        }
    }

    /// The pull-out torque at `steps_s` (either direction), N·m: the robot
    /// file's curve, linear between its points, flat beyond the last.
    pub fn pull_out(&self, steps_s: f64) -> f64 {
        self.pull_out_near(steps_s, &mut 0)
    }

    /// [`MotorModel::pull_out`], its segment searched from `hint` (the
    /// segment of the last call, updated): a rotor's speed moves little
    /// between sub-steps.
    #[inline]
    fn pull_out_near(&self, steps_s: f64, hint: &mut usize) -> f64 {
        let s = steps_s.abs();
        let segs = &self.pull_out;
        let mut k = (*hint).min(segs.len() - 1);
        while k > 0 && s <= segs[k - 1].0 {
            k -= 1;
        }
        while s > segs[k].0 && k + 1 < segs.len() {
            k += 1;
        }
        *hint = k;
        if s > segs[k].0 {
            return 0.0;
        }
        let (_, at_zero, slope) = segs[k];
        at_zero + slope * s
    }

    /// Rotor plus wheel inertia, kg·m².
    pub fn inertia(&self) -> f64 {
        self.inertia
    }

    /// Back-EMF damping against the field's speed, N·m·s/rad.
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// One full step, rad.
    pub fn step_rad(&self) -> f64 {
        self.step_rad
    }

    /// Rotor teeth: electrical radians per mechanical radian.
    pub fn teeth(&self) -> f64 {
        self.teeth
    }
}

/// The state of one rotor.
#[derive(Clone, Debug, Default)]
pub struct Rotor {
    /// Rotor (and wheel) angle, rad.
    pub angle: f64,
    /// Rotor speed, rad/s.
    pub speed: f64,
    commanded: i64,
    last_pulse_s: Option<f64>,
    interval_s: f64,
    direction: f64,
    /// The field's mean speed while pulses keep coming, rad/s.
    field_rad_s: f64,
    cycles_slipped: i64,
    lost: u64,
    /// The pull-out curve's segment of the last torque.
    segment: usize,
}

impl Rotor {
    /// A step pulse at simulated time `t_s`.
    pub fn pulse(&mut self, forward: bool, t_s: f64) {
        let dir = if forward { 1.0 } else { -1.0 };
        self.commanded += dir as i64;
        if let Some(last) = self.last_pulse_s {
            self.interval_s = t_s - last;
        }
        self.direction = dir;
        self.last_pulse_s = Some(t_s);
        if self.interval_s > 0.0 {
            self.field_rad_s = self.direction / self.interval_s;
        }
    }

    /// At rest on its field, the angle and the step count back at zero,
    /// no pulses coming (the mouse lifted and set down); the steps lost so
    /// far stay counted.
    pub fn settle(&mut self) {
        *self = Rotor {
            lost: self.lost,
            ..Rotor::default()
        };
    }

    /// Steps lost so far.
    pub fn lost_steps(&self) -> u64 {
        self.lost
    }

    /// The field's mean speed, rad/s: one step per last pulse interval
    /// while pulses keep coming, zero once the next one is overdue.
    #[inline]
    fn field_speed(&self, m: &MotorModel, t_s: f64) -> f64 {
        match self.last_pulse_s {
            Some(last) if self.interval_s > 0.0 && t_s - last <= self.interval_s => {
                self.field_rad_s * m.step_rad
            }
            _ => 0.0,
        }
    }

    /// The step rate the rotor is driven at, steps/s (negative backwards,
    /// zero once the next pulse is overdue).
    pub fn step_rate(&self, m: &MotorModel, t_s: f64) -> f64 {
        self.field_speed(m, t_s) * m.steps_per_rad
    }

    /// The motor's drive on the rotor now, N·m: its torque at a rotor
    /// speed ω is `drive − damping·ω` ([`MotorModel::damping`]). The drive
    /// is the field's pull at the rotor's angle plus the back-EMF damping's
    /// pull toward the field's speed; split so that a sub-step can take the
    /// damping at the speed it ends with (see [`crate::physics::tyre::wheel`]).
    #[inline]
    pub fn drive(&mut self, m: &MotorModel, t_s: f64) -> f64 {
        let steps_s = self.speed * m.steps_per_rad;
        let e = m.teeth * (self.commanded as f64 * m.step_rad - self.angle);
        let pull_out = m.pull_out_near(steps_s, &mut self.segment);
        let r = e - self.cycles_slipped as f64 * (2.0 * PI);
        pull_out * sine(r) + m.damping * self.field_speed(m, t_s)
    }

    /// The speed acting over `dt`: turns the rotor. A slipped electrical
    /// cycle counts as four lost steps.
    #[inline]
    pub fn turn(&mut self, m: &MotorModel, dt: f64) {
        self.angle += self.speed * dt;
        let e = m.teeth * (self.commanded as f64 * m.step_rad - self.angle);
        // Inside the cycle it is in (the common case) nothing slipped.
        let low = (2 * self.cycles_slipped - 1) as f64 * PI;
        if (low..low + 2.0 * PI).contains(&e) {
            return;
        }
        let cycles = ((e + PI) * (0.5 / PI)).floor() as i64;
        if cycles != self.cycles_slipped {
            self.lost += 4 * (cycles - self.cycles_slipped).unsigned_abs();
            self.cycles_slipped = cycles;
        }
    }

    /// One sub-step with no load: the speed from the drive, its damping
    /// taken at the new speed, then the turn.
    #[cfg(test)]
    fn advance(&mut self, m: &MotorModel, t_s: f64, dt: f64) {
        let drive = self.drive(m, t_s);
        let a = dt / m.inertia;
        self.speed = (self.speed + a * drive) / (1.0 + a * m.damping);
        self.turn(m, dt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sine_is_within_1e_15_of_libm_over_the_cycle_and_beyond() {
        let worst = (-200_000..=200_000)
            .map(|i| i as f64 * PI / 50_000.0)
            .map(|x| (sine(x) - x.sin()).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-15, "{worst:e}");
    }

    fn motor() -> MotorModel {
        MotorModel::new(&Stepper {
            step_angle_deg: 1.8,
            rotor_inertia_kg_m2: 5e-6,
            pull_out: vec![(0.0, 120.0), (2000.0, 35.0)],
            damping_mn_m_s: 10.0,
        })
    }

    #[test]
    fn an_unloaded_rotor_follows_its_steps_and_settles_on_the_last() {
        let m = motor();
        let mut r = Rotor::default();
        let mut t = 0.0;
        // Ten steps at 500 steps/s, then 50 ms at rest.
        for i in 0..30 {
            if i < 10 {
                r.pulse(true, t);
            }
            for _ in 0..200 {
                r.advance(&m, t, 1e-5);
                t += 1e-5;
            }
            if i < 10 {
                // Never more than a step behind while stepping.
                assert!((i + 1) as f64 * m.step_rad() - r.angle < m.step_rad());
            }
        }
        assert!(
            (r.angle - 10.0 * m.step_rad()).abs() < 0.02 * m.step_rad(),
            "{}",
            r.angle
        );
        assert_eq!(r.lost_steps(), 0);
    }

    #[test]
    fn a_rotor_held_back_by_more_than_its_torque_loses_steps() {
        let m = motor();
        let mut r = Rotor::default();
        // Steps far too fast for the rotor's inertia: 20 000 steps/s at once.
        let mut t = 0.0;
        for _ in 0..200 {
            r.pulse(true, t);
            for _ in 0..5 {
                r.advance(&m, t, 1e-5);
                t += 1e-5;
            }
        }
        assert!(r.lost_steps() >= 4, "{}", r.lost_steps());
        assert_eq!(r.lost_steps() % 4, 0);
    }
}
