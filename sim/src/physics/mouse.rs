//! The physical mouse: the rapier body, two stepper-driven wheels with
//! tyres, and the skids, advanced together.
//!
//! In each physics step the rotors are first integrated (in sub-steps, so
//! that each step pulse lands at its exact time), then the tyre and skid
//! impulses of [`crate::physics::tyre`] are applied to the body and the wheels, then
//! rapier moves the body (and resolves any wall contact). The body moves
//! only through rapier.

use firmware_core::Motor;
use nalgebra::Vector2;

use crate::log::record::Wheel;
use crate::mazefile::MazeFile;
use crate::physics::load::{Loads, Support};
use crate::physics::stepper::{MotorModel, Rotor};
use crate::physics::tyre::{self, Brush, Contact, Motion};
use crate::physics::world::{Pose, World};
use crate::robot::Robot;

/// Rotor and tyre sub-step, s. The rotor's speed is solved implicitly
/// in each ([`tyre::wheel`]), so the results hardly depend on it: the
/// yaw ringing is the same at an eighth of it (`mousetwin validate`,
/// check 8), and so are the other checks but for a few milliseconds of
/// the launches' slides (docs/physics.md, "Sub-steps"). Pulses land on
/// their ticks whatever the sub-step.
pub const ROTOR_DT: f64 = 2e-4;

/// What one physics step measured.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepSample {
    /// Largest slip speed of each sliding tyre (left, right) during the
    /// step, m/s (0 while the tyre sticks).
    pub slip: [f64; 2],
    /// Distance each tyre slid during the step, m.
    pub slid: [f64; 2],
    /// Acceleration of the centre of mass across the heading, m/s².
    pub lateral: f64,
    /// Acceleration of the centre of mass along the heading, m/s².
    pub forward: f64,
}

/// The mouse in its world.
pub struct Mouse {
    /// The rapier world holding the body.
    pub world: World,
    motor: MotorModel,
    rotors: [Rotor; 2],
    wheel_r: f64,
    half_track: f64,
    inv_mass: f64,
    inv_inertia: f64,
    tyre_mu: f64,
    skid_mu: f64,
    /// Fraction of the tyres' μ the floor gives now (a fault lowers it).
    grip: f64,
    support: Support,
    /// The skids' contact points, body frame, m.
    skids: [(f64, f64); 2],
    /// The centre of mass's acceleration over the last step (forward,
    /// leftward), m/s²: what moves the load between the contacts.
    accel: (f64, f64),
    loads: Loads,
    dt: f64,
    /// The rotor and tyre sub-step, s.
    rotor_dt: f64,
    time: f64,
    wheels: [Contact; 2],
    skid_points: [Contact; 2],
    brushes: [Brush; 2],
    impulse: [Vector2<f64>; 4],
    motion: Motion,
    slip: [f64; 2],
    slid: [f64; 2],
    /// The body's pose since the last rapier step (only a step moves it).
    pose: Pose,
    /// The centre of mass's velocity since the last step, m/s.
    velocity: Vector2<f64>,
}

impl Mouse {
    /// The mouse at rest at `pose` in `maze` (None: an open floor), with
    /// physics steps of `dt` seconds.
    pub fn new(maze: Option<&MazeFile>, robot: &Robot, pose: Pose, dt: f64) -> Mouse {
        let skid = |i: usize| {
            robot
                .skids_mm
                .get(i)
                .map_or((0.0, 0.0), |&(x, y)| (x / 1000.0, y / 1000.0))
        };
        let mut mouse = Mouse {
            world: World::new(maze, robot, pose, dt),
            motor: MotorModel::new(&robot.motor),
            rotors: Default::default(),
            wheel_r: robot.wheel_radius_mm / 1000.0,
            half_track: robot.track_mm / 2000.0,
            inv_mass: 1.0 / robot.mass_kg,
            inv_inertia: 1.0 / robot.yaw_inertia_kg_m2,
            tyre_mu: robot.tyre_mu,
            skid_mu: robot.skid_mu,
            grip: 1.0,
            support: Support::new(robot),
            skids: [skid(0), skid(1)],
            accel: (0.0, 0.0),
            loads: Loads::default(),
            dt,
            rotor_dt: ROTOR_DT,
            time: 0.0,
            wheels: [EMPTY; 2],
            skid_points: [EMPTY; 2],
            brushes: [Brush {
                stiffness: robot.tyre_stiffness_n_m,
                damping: robot.tyre_damping_n_s_m,
                deflection: Vector2::zeros(),
            }; 2],
            impulse: [Vector2::zeros(); 4],
            motion: Motion {
                velocity: Vector2::zeros(),
                yaw_rate: 0.0,
            },
            slip: [0.0; 2],
            slid: [0.0; 2],
            pose,
            velocity: Vector2::zeros(),
        };
        mouse.prepare();
        mouse
    }

    /// A step pulse to `motor` now.
    pub fn pulse(&mut self, motor: Motor, forward: bool) {
        self.rotors[motor as usize].pulse(forward, self.time);
    }

    /// Each wheel (left, right) now: angle, speed, step rate and rim speed
    /// (slip is the step sample's).
    pub fn wheels(&self) -> [Wheel; 2] {
        self.rotors.each_ref().map(|r| Wheel {
            angle_rad: r.angle,
            speed_rad_s: r.speed,
            step_rate: r.step_rate(&self.motor, self.time),
            rim_m_s: r.speed * self.wheel_r,
            slip_m_s: 0.0,
        })
    }

    /// Sets the rotor and tyre sub-step, s ([`ROTOR_DT`] unless set): a
    /// finer one shows that the results have converged.
    pub fn set_rotor_dt(&mut self, h: f64) {
        self.rotor_dt = h;
    }

    /// Sets the fraction of the tyres' μ the floor gives, from the next
    /// physics step on.
    pub fn set_grip(&mut self, grip: f64) {
        self.grip = grip;
    }

    /// The handler's touch: the mouse picked up and set down at rest at
    /// `pose`, its rotors at rest on their last step, at time `t_s`.
    pub fn place(&mut self, pose: Pose, t_s: f64) {
        self.world.place(pose);
        for r in &mut self.rotors {
            r.settle();
        }
        for b in &mut self.brushes {
            b.deflection = Vector2::zeros();
        }
        self.accel = (0.0, 0.0);
        self.time = t_s;
        self.prepare();
    }

    /// Steps lost by both motors so far.
    pub fn lost_steps(&self) -> u64 {
        self.rotors.iter().map(Rotor::lost_steps).sum()
    }

    /// The mouse's pose now (the axle midpoint).
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// The normal loads on the wheels and skids in the step under way.
    pub fn loads(&self) -> Loads {
        self.loads
    }

    /// The body's pose and velocity, read from rapier, then its contacts.
    fn prepare(&mut self) {
        self.read_body();
        self.place_contacts();
    }

    /// The body's pose and velocity, read from rapier.
    fn read_body(&mut self) {
        self.pose = self.world.pose();
        let ((vx, vy), yaw_rate) = self.world.velocity();
        self.velocity = Vector2::new(vx, vy);
        self.motion = Motion {
            velocity: self.velocity,
            yaw_rate,
        };
    }

    /// The contacts at the body's pose, with the loads the last step's
    /// acceleration leaves on them; friction impulses reset.
    fn place_contacts(&mut self) {
        let pose = self.pose;
        let (s, c) = pose.heading.sin_cos();
        // A body-frame point in the world frame (one sine and cosine for
        // all of them), and its offset from the centre of mass.
        let apply = |(bx, by): (f64, f64)| (pose.x + c * bx - s * by, pose.y + s * bx + c * by);
        let com = apply((self.world.com_ahead(), 0.0));
        let offset = |b: (f64, f64)| {
            let (wx, wy) = apply(b);
            Vector2::new(wx - com.0, wy - com.1)
        };
        let roll = Vector2::new(c, s);
        self.loads = self.support.loads(self.accel.0, self.accel.1);
        let wheel = |side: f64, load: f64| Contact {
            offset: offset((0.0, side * self.half_track)),
            roll,
            limit: self.tyre_mu * load * self.grip,
        };
        let skid = |at: (f64, f64), load: f64| Contact {
            offset: offset(at),
            roll,
            limit: self.skid_mu * load,
        };
        let l = self.loads;
        self.wheels = [wheel(1.0, l.wheels[0]), wheel(-1.0, l.wheels[1])];
        self.skid_points = [
            skid(self.skids[0], l.skids[0]),
            skid(self.skids[1], l.skids[1]),
        ];
        self.impulse = [Vector2::zeros(); 4];
        self.slip = [0.0; 2];
        self.slid = [0.0; 2];
    }

    /// Integrates the rotors, with the tyres and skids acting on them and
    /// on the body, up to time `t` (s).
    pub fn advance_rotors(&mut self, t: f64) {
        let r = self.wheel_r;
        let (inertia, damping) = (self.motor.inertia(), self.motor.damping());
        let (inv_mass, inv_inertia) = (self.inv_mass, self.inv_inertia);
        // The loop works on locals, written back once at the end.
        let mut motion = self.motion;
        let mut time = self.time;
        let (wheels, skids) = (self.wheels, self.skid_points);
        while time < t - 1e-12 {
            let h = (t - time).min(self.rotor_dt);
            let body = motion;
            for (w, c) in wheels.iter().enumerate() {
                let rotor = &mut self.rotors[w];
                let wheel = tyre::Rim {
                    radius: r,
                    inertia,
                    damping,
                    speed: rotor.speed,
                    drive: rotor.drive(&self.motor, time),
                };
                let (speed, f) = tyre::wheel(c, &mut self.brushes[w], &body, wheel, h);
                rotor.speed = speed;
                rotor.turn(&self.motor, h);
                tyre::push(c, &mut motion, f.force, h, inv_mass, inv_inertia);
                self.impulse[w] += f.force * h;
                if f.sliding {
                    self.slip[w] = self.slip[w].max(f.slip);
                    self.slid[w] += f.slip * h;
                }
            }
            for (k, c) in skids.iter().enumerate() {
                if c.limit == 0.0 {
                    // Lifted: the body rests on the other skid.
                    continue;
                }
                let f = tyre::skid(c, &body);
                tyre::push(c, &mut motion, f, h, inv_mass, inv_inertia);
                self.impulse[2 + k] += f * h;
            }
            time += h;
        }
        self.motion = motion;
        self.time = time;
    }

    /// One rapier step of `dt` with the friction impulses of the step; the
    /// rotors must have been advanced to the end of the step.
    pub fn step(&mut self) -> StepSample {
        let (vx, vy) = (self.velocity.x, self.velocity.y);
        let contacts = [
            self.wheels[0],
            self.wheels[1],
            self.skid_points[0],
            self.skid_points[1],
        ];
        // The step's friction impulses, summed about the centre of mass.
        let (mut linear, mut angular) = (Vector2::zeros(), 0.0);
        for (contact, p) in contacts.iter().zip(self.impulse) {
            linear += p;
            angular += contact.offset.perp(&p);
        }
        self.world.push((linear.x, linear.y), angular);
        self.world.step();
        let (slip, slid) = (self.slip, self.slid);
        self.read_body();
        let (s, c) = self.pose.heading.sin_cos();
        let (ax, ay) = (
            (self.velocity.x - vx) / self.dt,
            (self.velocity.y - vy) / self.dt,
        );
        let (forward, lateral) = (c * ax + s * ay, -s * ax + c * ay);
        self.accel = (forward, lateral);
        self.place_contacts();
        StepSample {
            slip,
            slid,
            lateral,
            forward,
        }
    }
}

const EMPTY: Contact = Contact {
    offset: Vector2::new(0.0, 0.0),
    roll: Vector2::new(1.0, 0.0),
    limit: 0.0,
};
