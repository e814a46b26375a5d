//! Physics validation (`mousetwin validate`): the twin against first
//! principles, on an open floor, with step trains from a bench generator in
//! place of the firmware.
//!
//! 1. Turn radius: steady circles; the radius of the axle midpoint's path
//!    against the kinematic `R = (b/2)(v_R + v_L)/(v_R − v_L)`, within 2 %
//!    while `v²/R < 0.5·μ·g`; printed beside thesis table 4.4.
//! 2. Lateral slip: on a circle of fixed kinematic radius, speeding up
//!    slowly, sliding begins where the rigid-body weight transfer says the
//!    inner wheel's friction circle fills: `v²/R = μ·g·s₀ / (1 + 2μh/b)`
//!    (`s₀` the wheels' share of the weight at rest, `h` the centre of
//!    mass's height, `b` the track), within 0.05 μ·g.
//! 3. Longitudinal slip: an acceleration well below the rigid-body
//!    traction limit ([`traction_limit_mu_g`]) moves the body with the
//!    wheels; one well above it spins them, and the body then accelerates
//!    at the limit, within 0.05 μ·g.
//! 4. Lost steps: a step train accelerating beyond the motor's torque loses
//!    steps; the firmware's own tables lose none.
//! 5. (Printed only) each profile's motion against the grip margin and the
//!    pull-out torque.
//! 6. Yaw ringing: cruising at a profile's fast-run top speed, one wheel
//!    falls a step behind over 8 steps; the heading rings about its new value at
//!    a half period within 10 % of first principles,
//!    `π·√(I / (2·(b/2)²·k))`, `k` the tyre's stiffness in series with the
//!    motor's (`teeth · pull-out torque / r²` at the rim).

use firmware_core::motion::motor::{Counts, Leg, Profile};
use firmware_core::{AccelTable, Motor, Rel, Tables};
use serde::Serialize;

use crate::physics::mouse::{Mouse, ROTOR_DT, StepSample};
use crate::physics::stepper::MotorModel;
use crate::physics::world::Pose;
use crate::robot::{FirmwareParams, G, Robot};
use crate::twin::judge::MovingMean;

/// Physics rate of the checks, steps/s (the scenes' default).
const PHYSICS_HZ: f64 = 1000.0;

/// Physics steps in the judge's 10 ms mean of an acceleration.
const MEAN_STEPS: usize = (PHYSICS_HZ / 100.0) as usize;

/// Launches up to the traction limit less this share of μ·g must hold:
/// the full-step torque ripple makes the tyres slide now and then a little
/// below the limit (see docs/physics.md).
const HOLDS_BELOW_MU_G: f64 = 0.15;

/// How far (in μ·g) a slip onset or a spinning launch's acceleration may
/// lie from the rigid-body formula.
const FORMULA_MU_G: f64 = 0.05;

/// How far a clothoid's measured lateral peak may be from first
/// principles' (v²/R and its ramp's overshoot on the yaw mode): room for
/// the firmware's held wheel speeds being whole timer counts and its
/// ramps whole table steps (the shipped turns are within 2 %).
const TURN_PEAK_TOLERANCE: f64 = 0.05;

/// The wheels' share of the weight at rest: the rest is on the skid on
/// the side of the centre of mass, `x_c / x_skid` of it.
pub fn rest_wheel_share(robot: &Robot) -> f64 {
    let xc = robot.com_ahead_mm;
    robot
        .skids_mm
        .iter()
        .find(|s| xc != 0.0 && s.0.signum() == xc.signum())
        .map_or(1.0, |s| 1.0 - xc / s.0)
}

/// Where a steady turn's inner tyre begins to slide, over μ·g: each wheel
/// pushes half of `m·a_y`, and the inner one carries
/// `N_w/2 − m·a_y·h/b`, so `a_y = μ·g·s₀ / (1 + 2μh/b)`.
pub fn circle_onset_mu_g(robot: &Robot) -> f64 {
    rest_wheel_share(robot) / (1.0 + 2.0 * robot.tyre_mu * robot.com_height_mm / robot.track_mm)
}

/// The largest forward acceleration the tyres give, over μ·g: the tyres
/// push μ·N_w while the loaded skid drags μ_s·N_skid, and pitch moves the
/// load to the back skid (`N_b·|x_b| = m·(a·h − g·x_c)`) or off the front
/// one (`N_f·x_f = m·(g·x_c − a·h)`). Solved for `a`.
pub fn traction_limit_mu_g(robot: &Robot) -> f64 {
    let (mu, mus) = (robot.tyre_mu, robot.skid_mu);
    let (xc, h) = (robot.com_ahead_mm, robot.com_height_mm);
    let skid = |back: bool| {
        robot
            .skids_mm
            .iter()
            .find(|s| (s.0 < 0.0) == back)
            .map(|s| s.0)
    };
    // Tipped back: a = μg − (μ + μs)(a·h − g·xc)/|xb|.
    let back = skid(true).map(|xb| {
        let k = (mu + mus) / xb.abs();
        G * (mu + k * xc) / (1.0 + k * h)
    });
    // Still on the front skid: a = μg − (μ + μs)(g·xc − a·h)/xf.
    let front = skid(false).map(|xf| {
        let k = (mu + mus) / xf;
        G * (mu - k * xc) / (1.0 - k * h)
    });
    let a = match (back, front) {
        (Some(a), _) if a * h >= G * xc => a,
        (_, Some(a)) if a * h <= G * xc => a,
        (Some(a), _) | (_, Some(a)) => a,
        (None, None) => mu * G,
    };
    a / (mu * G)
}

/// A tyre sliding this long without a break (s) has lost its grip. Shorter
/// slides are the full-step jerk: each step from rest snaps the light rotor
/// ahead of the heavy body for a few milliseconds.
const SLIDING_S: f64 = 0.02;

/// Pulse times of one motor, s (ascending), forward steps.
type Train = Box<dyn Iterator<Item = f64>>;

/// Pulses at constant acceleration `beta` (steps/s²) from rest up to
/// `rate` (steps/s), then at that rate, starting at `t0`.
fn ramp(beta: f64, rate: f64, t0: f64) -> Train {
    if rate <= 0.0 {
        return Box::new(std::iter::empty());
    }
    let n_ramp = (rate * rate / (2.0 * beta)).floor() as u64;
    let t_ramp = (2.0 * n_ramp as f64 / beta).sqrt();
    Box::new((1..).map(move |n: u64| {
        if n <= n_ramp {
            t0 + (2.0 * n as f64 / beta).sqrt()
        } else {
            t0 + t_ramp + (n - n_ramp) as f64 / rate
        }
    }))
}

/// The firmware's ramp: table counts up to index `top`, `hold` steps
/// there, and down to rest, at timer clock `f`.
fn table_train(table: &AccelTable, f: f64, top: u16, hold: u32) -> Train {
    let up = (0..top).map(|n| table.count(n));
    let cruise = std::iter::repeat_n(table.count(top), hold as usize);
    let down = (0..top).rev().map(|n| table.count(n));
    let mut t = 0.0;
    let counts: Vec<u32> = up.chain(cruise).chain(down).collect();
    Box::new(counts.into_iter().map(move |c| {
        t += c as f64 / f;
        t
    }))
}

/// The mouse on an open floor driven by two step trains.
struct Rig {
    mouse: Mouse,
    trains: [std::iter::Peekable<Train>; 2],
    dt: f64,
    t: f64,
}

impl Rig {
    fn new(robot: &Robot, left: Train, right: Train) -> Rig {
        let dt = 1.0 / PHYSICS_HZ;
        let pose = Pose {
            x: 0.0,
            y: 0.0,
            heading: 0.0,
        };
        Rig {
            mouse: Mouse::new(None, robot, pose, dt),
            trains: [left.peekable(), right.peekable()],
            dt,
            t: 0.0,
        }
    }

    /// One physics step with every pulse due in it.
    fn step(&mut self) -> StepSample {
        let end = self.t + self.dt;
        loop {
            let next = [0, 1]
                .into_iter()
                .filter_map(|m| self.trains[m].peek().map(|&t| (t, m)))
                .filter(|&(t, _)| t <= end)
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let Some((t, m)) = next else { break };
            self.mouse.advance_rotors(t);
            self.trains[m].next();
            self.mouse
                .pulse(if m == 0 { Motor::Left } else { Motor::Right }, true);
        }
        self.mouse.advance_rotors(end);
        self.t = end;
        self.mouse.step()
    }
}

/// One steady circle.
#[derive(Clone, Debug, Serialize)]
pub struct CircleRow {
    /// Left and right wheel speeds, m/s.
    pub wheels_m_s: (f64, f64),
    /// Kinematic radius of the axle midpoint's path, m.
    pub kinematic_m: f64,
    /// The twin's radius, m.
    pub twin_m: f64,
    /// Relative difference.
    pub error: f64,
    /// v²/R over μ·g.
    pub lateral_mu_g: f64,
    /// The thesis' measured radius for this wheel-speed pair (table 4.4), m.
    pub thesis_m: Option<f64>,
}

/// Table 4.4's wheel speeds (m/s) and measured radii (m).
pub const TABLE_4_4: [((f64, f64), f64); 3] = [
    ((0.0, 0.05), 0.256),
    ((0.05, 0.10), 0.468),
    ((0.10, 0.15), 0.614),
];

/// Wheel-speed pairs (m/s) of the radius check beyond table 4.4.
pub const CIRCLES: [(f64, f64); 5] = [(0.2, 0.3), (0.3, 0.9), (0.5, 0.7), (0.8, 1.0), (1.0, 1.1)];

/// Drives a steady circle and measures its radius.
pub fn circle(robot: &Robot, (vl, vr): (f64, f64)) -> CircleRow {
    let step = robot.step_m();
    // Both wheels reach speed at the same time: accelerations ∝ speeds,
    // the faster at 1 m/s².
    let beta = |v: f64| (v / vl.max(vr)) * 1.0 / step;
    let train = |v: f64| {
        if v > 0.0 {
            ramp(beta(v), v / step, 0.0)
        } else {
            Box::new(std::iter::empty()) as Train
        }
    };
    let mut rig = Rig::new(robot, train(vl), train(vr));
    let settle = vl.max(vr) / 1.0 + 0.5;
    while rig.t < settle {
        rig.step();
    }
    let b = robot.track_mm / 1000.0;
    let kinematic = b / 2.0 * (vr + vl) / (vr - vl);
    let omega = (vr - vl) / b;
    // About 300° of circle, at most 6 s.
    let span = (5.2 / omega).min(6.0);
    let (mut length, mut turned) = (0.0, 0.0);
    let mut prev = rig.mouse.world.pose();
    let mut lateral = 0.0;
    let mut n = 0.0;
    while rig.t < settle + span {
        let s = rig.step();
        let p = rig.mouse.world.pose();
        length += ((p.x - prev.x).powi(2) + (p.y - prev.y).powi(2)).sqrt();
        turned += angle_diff(p.heading, prev.heading);
        lateral += s.lateral;
        n += 1.0;
        prev = p;
    }
    let twin = length / turned.abs();
    CircleRow {
        wheels_m_s: (vl, vr),
        kinematic_m: kinematic,
        twin_m: twin,
        error: twin / kinematic - 1.0,
        lateral_mu_g: (lateral / n).abs() / (robot.tyre_mu * G),
        thesis_m: TABLE_4_4
            .iter()
            .find(|(w, _)| *w == (vl, vr))
            .map(|&(_, r)| r),
    }
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = a - b;
    d.sin().atan2(d.cos())
}

/// Where sliding began on a speeding-up circle.
#[derive(Clone, Debug, Serialize)]
pub struct SlipOnset {
    /// Kinematic radius, m.
    pub radius_m: f64,
    /// Centripetal acceleration when the tyres began to slide, over μ·g.
    pub onset_mu_g: f64,
    /// What the rigid-body weight transfer predicts
    /// ([`circle_onset_mu_g`]).
    pub predicted_mu_g: f64,
}

/// Speeds up on a circle of kinematic radius 0.3 m until the tyres slide.
pub fn lateral_slip(robot: &Robot) -> SlipOnset {
    let step = robot.step_m();
    let (r, half_b) = (0.3, robot.track_mm / 2000.0);
    let centre_accel = 0.15; // m/s², slow enough to be quasi-steady
    let (kl, kr) = ((r - half_b) / r, (r + half_b) / r);
    let top = 3.0; // m/s, beyond any grip
    let mut rig = Rig::new(
        robot,
        ramp(centre_accel * kl / step, top * kl / step, 0.0),
        ramp(centre_accel * kr / step, top * kr / step, 0.0),
    );
    let mu_g = robot.tyre_mu * G;
    let mut onset = f64::NAN;
    let mut sliding_for = 0.0;
    let mut window = MovingMean::new(MEAN_STEPS);
    while rig.t < top / centre_accel {
        let s = rig.step();
        let mean = window.push(s.lateral.abs());
        let sliding = s.slip[0].max(s.slip[1]) > robot.slip_threshold_m_s;
        sliding_for = if sliding { sliding_for + rig.dt } else { 0.0 };
        if sliding_for >= SLIDING_S {
            onset = mean / mu_g;
            break;
        }
    }
    SlipOnset {
        radius_m: r,
        onset_mu_g: onset,
        predicted_mu_g: circle_onset_mu_g(robot),
    }
}

/// A straight launch at a commanded acceleration.
#[derive(Clone, Debug, Serialize)]
pub struct Launch {
    /// Commanded acceleration over μ·g.
    pub commanded_mu_g: f64,
    /// Largest tyre slip speed, m/s.
    pub peak_slip_m_s: f64,
    /// Distance the tyres slid (mean of the two), m.
    pub slid_m: f64,
    /// Longest unbroken slide, s.
    pub longest_slide_s: f64,
    /// Body acceleration over the whole launch (its speed at the end over
    /// the time), over μ·g.
    pub mean_mu_g: f64,
    /// Body acceleration over the launch's last 0.1 s, over μ·g.
    pub body_mu_g: f64,
    /// The rigid-body traction limit ([`traction_limit_mu_g`]).
    pub limit_mu_g: f64,
    /// Whether the wheels slid.
    pub slipped: bool,
}

/// Launches straight at `mu_g` times μ·g for 0.15 s.
pub fn launch(robot: &Robot, mu_g: f64) -> Launch {
    let step = robot.step_m();
    let a = mu_g * robot.tyre_mu * G;
    let beta = a / step;
    let mut rig = Rig::new(robot, ramp(beta, 1e9, 0.0), ramp(beta, 1e9, 0.0));
    let (mut peak, mut slid): (f64, f64) = (0.0, 0.0);
    let (mut run, mut longest): (f64, f64) = (0.0, 0.0);
    let speed = |rig: &Rig| {
        let ((vx, vy), _) = rig.mouse.world.velocity();
        vx.hypot(vy)
    };
    let mut early = None;
    while rig.t < 0.15 {
        if early.is_none() && rig.t >= 0.05 - 1e-9 {
            early = Some((rig.t, speed(&rig)));
        }
        let s = rig.step();
        peak = peak.max(s.slip[0].max(s.slip[1]));
        slid += (s.slid[0] + s.slid[1]) / 2.0;
        run = if s.slip[0].max(s.slip[1]) > robot.slip_threshold_m_s {
            run + rig.dt
        } else {
            0.0
        };
        longest = longest.max(run);
    }
    let (t0, v0) = early.unwrap_or((0.0, 0.0));
    Launch {
        commanded_mu_g: mu_g,
        peak_slip_m_s: peak,
        slid_m: slid,
        longest_slide_s: longest,
        mean_mu_g: speed(&rig) / rig.t / (robot.tyre_mu * G),
        body_mu_g: (speed(&rig) - v0) / (rig.t - t0) / (robot.tyre_mu * G),
        limit_mu_g: traction_limit_mu_g(robot),
        slipped: longest >= SLIDING_S,
    }
}

/// Steps lost by one step train.
#[derive(Clone, Debug, Serialize)]
pub struct StepTrain {
    /// What was commanded.
    pub name: String,
    /// Steps lost by the two motors.
    pub lost_steps: u64,
}

/// A ramp at `beta` steps/s² up to `rate` steps/s, held to 0.5 s.
pub fn overdrive(robot: &Robot, beta: f64, rate: f64) -> StepTrain {
    let mut rig = Rig::new(robot, ramp(beta, rate, 0.0), ramp(beta, rate, 0.0));
    let end = rate / beta + 0.3;
    while rig.t < end {
        rig.step();
    }
    StepTrain {
        name: format!("ramp {beta:.0} steps/s² to {rate:.0} steps/s"),
        lost_steps: rig.mouse.lost_steps(),
    }
}

/// Profile `name`'s search and fast-run ramps (its own tables): up, ten
/// cells at speed (a search's at its sprint speed if it sprints, a fast
/// run's at its sprint speed), down.
pub fn firmware_ramps(robot: &Robot, name: &str, profile: &FirmwareParams) -> Vec<StepTrain> {
    let cfg = robot.firmware_config(profile, 180, 12.0, 1, 900.0);
    let f = cfg.timer_hz as f64;
    let tables = firmware_core::Tables::new(&cfg);
    let cell_steps = (0.18 / robot.step_m()) as u32;
    [
        (
            "search",
            &tables.search,
            cfg.search_speed.max(cfg.search_sprint_speed as u32),
        ),
        ("fast run", &tables.fast, cfg.fast_sprint_speed),
    ]
    .into_iter()
    .map(|(run, table, speed)| {
        let top = table.index_for(cfg.timer_hz, speed);
        let train = || table_train(table, f, top, 10 * cell_steps);
        let mut rig = Rig::new(robot, train(), train());
        let total: f64 = (0..top)
            .map(|n| 2.0 * table.count(n) as f64 / f)
            .sum::<f64>()
            + 10.0 * cell_steps as f64 * table.count(top) as f64 / f;
        while rig.t < total + 0.2 {
            rig.step();
        }
        StepTrain {
            name: format!("{name} profile: {run} table to {speed} steps/s"),
            lost_steps: rig.mouse.lost_steps(),
        }
    })
    .collect()
}

/// Where a continuous 90° turn at search speed ends against its
/// kinematic end, in the frame of the exit heading.
#[derive(Clone, Debug, Serialize)]
pub struct ArcOffset {
    /// Outside the turn (positive) or inside, mm.
    pub outside_mm: f64,
    /// Behind (positive) or ahead of the kinematic pose, mm.
    pub behind_mm: f64,
    /// Heading short of the kinematic one, degrees.
    pub under_deg: f64,
    /// How far the heading swings about its mean from 0.05 s after the
    /// arc to the reading (half the largest minus the smallest), degrees:
    /// the body ringing in yaw after the arc's end.
    pub swing_deg: f64,
    /// How far the tyres slid (both together) from the arc's start to the
    /// reading, mm.
    pub slid_mm: f64,
    /// The largest lateral acceleration from the arc's start on, as the
    /// judge takes it (a 10 ms mean), over μ·g.
    pub peak_lateral_mu_g: f64,
    /// The turn's v²/R at its centre speed and radius, over μ·g.
    pub nominal_mu_g: f64,
    /// A clothoid's lateral peak from first principles: v²/R times the
    /// overshoot its yaw rate's ramp leaves on the yaw mode
    /// ([`ramp_overshoot`] with [`yaw_mode`] at the turn's speed, the ramp
    /// as long as `firmware_core::Config::turn_accel` makes it). None for
    /// the thesis'
    /// turn, whose inner wheel slides (docs/physics.md, "Clothoid turns").
    pub predicted_mu_g: Option<f64>,
}

/// Which run's turn an arc check drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum TurnOf {
    /// The search's: its speed, from the search table.
    Search,
    /// A fast run's: the fast-run turn speed, from the fast table.
    FastRun,
}

/// A straight cell at the turn's speed, the firmware's uncalibrated right
/// turn (the thesis': its radius, outer wheel at speed, inner eased in and
/// out; a clothoid: the firmware's own legs and timer counts,
/// [`firmware_core::motion::arc`]), and straight on: the body against the
/// pulses' kinematic pose 0.25 s after the arc, its heading's swing over
/// the last 0.2 s of that, and what the tyres slid from the arc's start.
pub fn arc_offset(robot: &Robot, profile: &FirmwareParams, turn: TurnOf) -> ArcOffset {
    let cfg = robot.firmware_config(profile, 180, 12.0, 1, 900.0);
    let step = robot.step_m();
    let (rate, beta) = match turn {
        TurnOf::Search => (cfg.search_turn_speed as f64, cfg.search_accel as f64),
        TurnOf::FastRun => (cfg.fast_turn_speed as f64, cfg.fast_accel as f64),
    };
    let mut left = Vec::new();
    let mut right = Vec::new();
    let n_ramp = (rate * rate / (2.0 * beta)) as usize;
    let mut t = 0.0;
    for n in 1..=n_ramp {
        t = (2.0 * n as f64 / beta).sqrt();
        left.push(t);
        right.push(t);
    }
    let cell_steps = (0.18 / step).round() as usize;
    for _ in 0..cell_steps {
        t += 1.0 / rate;
        left.push(t);
        right.push(t);
    }
    let (mut tl, mut tr) = (t, t);
    let arc_start = t;
    let clothoid = match turn {
        TurnOf::Search => cfg.search_clothoid_turns,
        TurnOf::FastRun => cfg.fast_clothoid_turns,
    };
    if clothoid {
        // The firmware's own legs and timer counts, entered at the turn
        // speed's index.
        let tables = Tables::new(&cfg);
        let (table, turn_table) = match turn {
            TurnOf::Search => (&tables.search, &tables.search_turn),
            TurnOf::FastRun => (&tables.fast, &tables.fast_turn),
        };
        let entry = table.index_for(cfg.timer_hz, rate as u32);
        let arc = cfg.turn_geometry(0, true, turn == TurnOf::FastRun).arc(
            table,
            entry,
            turn_table,
            Rel::Right,
        );
        let f = cfg.timer_hz as f64;
        for (leg, (t, train)) in arc
            .legs
            .into_iter()
            .zip([(&mut tl, &mut left), (&mut tr, &mut right)])
        {
            let mut counts = Counts::at_speed(table, turn_table, entry);
            for c in counts.leg(leg) {
                *t += c as f64 / f;
                train.push(*t);
            }
        }
    } else {
        // The thesis' turn as the firmware draws it (`Profile::Scaled`),
        // timed here at the exact turn speed.
        let (half_cell, half_track) = (
            0.09 - profile.turn_straight(turn == TurnOf::FastRun) / 1000.0,
            robot.track_mm / 2000.0,
        );
        let quarter = |r: f64| (std::f64::consts::FRAC_PI_2 * r / step).round() as usize;
        let (outer, inner) = (
            quarter(half_cell + half_track),
            quarter(half_cell - half_track),
        );
        let ramp = (inner / 5).max(1);
        let scale = (outer - ramp + 1) as f64 / (inner - ramp + 1) as f64;
        for _ in 0..outer {
            tl += 1.0 / rate;
            left.push(tl);
        }
        for k in 1..=inner {
            let edge = k.min(inner + 1 - k).min(ramp) as f64;
            tr += (1.0 + (scale - 1.0) * edge / ramp as f64) / rate;
            right.push(tr);
        }
    }
    let mut t = tl.max(tr);
    let end = t + 0.25;
    for _ in 0..2 * cell_steps {
        t += 1.0 / rate;
        left.push(t);
        right.push(t);
    }
    // The pulses' kinematic pose at `end`.
    let b = robot.track_mm / 1000.0;
    let mut ev: Vec<(f64, f64)> = left
        .iter()
        .map(|&t| (t, -step / b))
        .chain(right.iter().map(|&t| (t, step / b)))
        .filter(|&(t, _)| t <= end)
        .collect();
    ev.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut x, mut y, mut th) = (0.0f64, 0.0f64, 0.0f64);
    for (_, dth) in ev {
        th += dth / 2.0;
        x += step / 2.0 * th.cos();
        y += step / 2.0 * th.sin();
        th += dth / 2.0;
    }
    let train = |v: Vec<f64>| Box::new(v.into_iter()) as Train;
    let mut rig = Rig::new(robot, train(left), train(right));
    // After the arc both wheels step together: the kinematic heading
    // stays `th`.
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut slid = 0.0;
    let mut window = MovingMean::new(MEAN_STEPS);
    let mut peak: f64 = 0.0;
    while rig.t < end - 1e-9 {
        let sample = rig.step();
        let mean = window.push(sample.lateral);
        if rig.t > arc_start {
            slid += sample.slid[0] + sample.slid[1];
            peak = peak.max(mean.abs());
        }
        if rig.t >= end - 0.2 {
            let off = rig.mouse.world.pose().heading - th;
            (low, high) = (low.min(off), high.max(off));
        }
    }
    let p = rig.mouse.world.pose();
    let (s, c) = th.sin_cos();
    let (dx, dy) = (p.x - x, p.y - y);
    let mu_g = robot.tyre_mu * G;
    let nominal = robot.turn_lateral_m_s2(profile, rate, 180.0, turn == TurnOf::FastRun) / mu_g;
    ArcOffset {
        // A right turn: outside is to the left of the exit heading.
        outside_mm: (-s * dx + c * dy) * 1000.0,
        behind_mm: -(c * dx + s * dy) * 1000.0,
        // A right turn: short means the heading stayed above the target.
        under_deg: (p.heading - th).to_degrees(),
        swing_deg: ((high - low) / 2.0).to_degrees(),
        slid_mm: slid * 1000.0,
        peak_lateral_mu_g: peak / mu_g,
        nominal_mu_g: nominal,
        predicted_mu_g: clothoid.then(|| {
            let (half, zeta) = yaw_mode(robot, rate);
            // The firmware parts the wheels by Δ = v·b/R at its turn
            // acceleration (over the robot file's yaw period, or 0.1 s
            // without one).
            let fast = turn == TurnOf::FastRun;
            let delta = cfg.turn_parting(rate as u32, fast) as f64;
            let ramp = delta / cfg.turn_accel(rate as u32, fast) as f64;
            nominal * ramp_overshoot(zeta, half, ramp)
        }),
    }
}

/// Every check's results.
#[derive(Clone, Debug, Serialize)]
pub struct Validation {
    /// Steady circles: table 4.4's and faster.
    pub circles: Vec<CircleRow>,
    /// Lateral slip onset.
    pub lateral: SlipOnset,
    /// Launches below and above μ·g.
    pub launches: Vec<Launch>,
    /// Step trains beyond the motor and each profile's own.
    pub step_trains: Vec<StepTrain>,
    /// Where each profile's search and fast-run arcs end: its turn
    /// calibrations.
    pub arcs: Vec<(String, TurnOf, ArcOffset)>,
    /// Each profile's motion against the grip margin and the motor.
    pub limits: Vec<ProfileLimits>,
    /// Each profile's yaw ringing at its fast-run top speed.
    pub ringing: Vec<(String, YawRinging)>,
    /// The same with the rotors and tyres in sub-steps of an eighth of
    /// the twin's: the figures have converged if they agree.
    pub ringing_fine: Vec<(String, YawRinging)>,
    /// What each profile's search corrections cost the body.
    pub corrections: Vec<(String, CorrectionCost)>,
    /// How far each sprinting search falls behind its steps.
    pub sprints: Vec<(String, SprintDrift)>,
}

/// How the body rings in yaw after one wheel falls a step behind.
#[derive(Clone, Debug, Serialize)]
pub struct YawRinging {
    /// The cruising speed, steps/s.
    pub steps_s: u32,
    /// Half the ringing's period, ms: the median of the first six
    /// intervals between the heading's crossings of its settled value.
    pub half_period_ms: f64,
    /// Half the period from first principles, ms.
    pub predicted_ms: f64,
    /// The damping ratio, from the decay of successive swings.
    pub damping_ratio: f64,
    /// The damping ratio from first principles: the tyres' damping
    /// against the same stiffness.
    pub predicted_damping: f64,
    /// The first swing past the settled heading, °.
    pub overshoot_deg: f64,
    /// The largest swing about the settled heading left by the shaped
    /// correction once both its halves are made, °.
    pub shaped_swing_deg: f64,
    /// Steps between the shaped correction's halves.
    pub shaped_apart_steps: u32,
    /// How far the heading moved, settled, °.
    pub settled_deg: f64,
}

/// The heading (rad) at each physics step for 1 s after the right wheel,
/// cruising at a profile's fast-run top speed (reached on its fast-run
/// acceleration), starts to fall a step behind: its `n`-th pulse from
/// then on comes `late(n)` eighths of an interval later.
fn falling_behind(
    robot: &Robot,
    f: &FirmwareParams,
    late: impl Fn(u32) -> u32 + 'static,
    sub_step: f64,
) -> Vec<f64> {
    let rate = f.fast_top_speed as f64;
    let beta = f.fast_accel as f64;
    let kick = rate / beta + 0.3;
    let left = ramp(beta, rate, 0.0);
    let mut n = 0;
    let right = ramp(beta, rate, 0.0).map(move |t| {
        if t > kick {
            n += 1;
        }
        t + late(n) as f64 / 8.0 / rate
    });
    let mut rig = Rig::new(robot, left, Box::new(right));
    rig.mouse.set_rotor_dt(sub_step);
    let mut headings = Vec::new();
    while rig.t < kick + 1.0 {
        rig.step();
        if rig.t > kick {
            headings.push(rig.mouse.world.pose().heading);
        }
    }
    headings
}

/// The body's yaw mode from first principles with the motors stepping at
/// `steps_s`: its undamped half period (s) and damping ratio. Each wheel
/// holds the body through its tyre and its rotor's field in series
/// (stiffnesses `k_tyre` and `teeth·pull-out/r²`) at half the track from
/// the centre; ζ = c / (2·√(K·I)) with the tyres' damping at that arm.
fn yaw_mode(robot: &Robot, steps_s: f64) -> (f64, f64) {
    let motor = MotorModel::new(&robot.motor);
    let wheel = robot.wheel_radius_mm / 1000.0;
    let k_motor = motor.teeth() * motor.pull_out(steps_s) / (wheel * wheel);
    let k = 1.0 / (1.0 / robot.tyre_stiffness_n_m + 1.0 / k_motor);
    let arm = robot.track_mm / 2000.0;
    let stiffness = 2.0 * arm * arm * k;
    let half = std::f64::consts::PI * (robot.yaw_inertia_kg_m2 / stiffness).sqrt();
    let damping = 2.0 * arm * arm * robot.tyre_damping_n_s_m;
    (
        half,
        damping / (2.0 * (stiffness * robot.yaw_inertia_kg_m2).sqrt()),
    )
}

/// The largest yaw rate over its final value when the wheels' yaw rate
/// ramps linearly from 0 to its final value over `ramp_s`, for a yaw
/// mode of undamped half period `half_s` and damping ratio `zeta`: the
/// body's yaw rate r follows the wheels' r_w through the tyres' spring
/// and damper, r″ = ω²(r_w − r) + 2ζω(r_w′ − r′), ω = π / `half_s`; taken
/// as the judge takes the lateral acceleration (v·r at a steady speed),
/// the mean of 1 ms samples over 10 ms. Undamped, a ramp as long as the
/// period leaves no ringing (1.0); damped, none does.
pub fn ramp_overshoot(zeta: f64, half_s: f64, ramp_s: f64) -> f64 {
    let w = std::f64::consts::PI / half_s;
    let h = 1e-6;
    // One sample a physics step.
    let per_sample = (1.0 / (PHYSICS_HZ * h)).round() as u64;
    let (mut r, mut rd, mut peak) = (0.0f64, 0.0f64, 0.0f64);
    let mut window = MovingMean::new(MEAN_STEPS);
    let end = ramp_s + 20.0 * half_s;
    let mut i: u64 = 0;
    while (i as f64) * h < end {
        let t = i as f64 * h;
        let (rw, rw_d) = if t < ramp_s {
            (t / ramp_s, 1.0 / ramp_s)
        } else {
            (1.0, 0.0)
        };
        // Semi-implicit Euler: the speed first, the rate with it.
        rd += (w * w * (rw - r) + 2.0 * zeta * w * (rw_d - rd)) * h;
        r += rd * h;
        i += 1;
        if i.is_multiple_of(per_sample) {
            peak = peak.max(window.push(r));
        }
    }
    peak
}

/// The yaw ringing of a profile: cruising at its fast-run top speed, the
/// right wheel falls a step behind as the firmware's unshaped correction
/// makes it (8 intervals each 1/8 longer), and as its shaped one does
/// (4, and 4 more half the robot file's yaw period later).
pub fn yaw_ringing(robot: &Robot, f: &FirmwareParams) -> YawRinging {
    yaw_ringing_at(robot, f, ROTOR_DT)
}

/// [`yaw_ringing`] with the rotors and tyres integrated in sub-steps of
/// `sub_step` seconds instead of the twin's [`ROTOR_DT`]: whether the
/// twin's figures have converged.
pub fn yaw_ringing_at(robot: &Robot, f: &FirmwareParams, sub_step: f64) -> YawRinging {
    let headings = falling_behind(robot, f, |n| n.min(8), sub_step);
    // The halves as far apart as the firmware puts them at the top speed.
    let cfg = robot.firmware_config(f, 180, 12.0, 1, 900.0);
    let fast = firmware_core::Tables::new(&cfg).fast;
    let counts = fast.count(fast.index_for(cfg.timer_hz, cfg.fast_top_speed));
    let apart = cfg.yaw_half_period_steps(counts) as u32;
    let shaped = falling_behind(
        robot,
        f,
        move |n| n.min(4) + n.saturating_sub(apart).min(4),
        sub_step,
    );
    let before = headings.first().copied().unwrap_or(0.0);
    // Settled: the mean of the last 0.4 s, where the ringing has decayed
    // to a tenth.
    let settled_of = |h: &[f64]| {
        let tail = &h[h.len() * 6 / 10..];
        tail.iter().sum::<f64>() / tail.len() as f64
    };
    let settled = settled_of(&headings);
    let d: Vec<f64> = headings.iter().map(|h| h - settled).collect();
    let dt = 1.0 / PHYSICS_HZ;
    // The shaped correction's largest swing once both halves are made.
    let done = ((apart + 8) as f64 / f.fast_top_speed as f64 / dt).ceil() as usize;
    let shaped_settled = settled_of(&shaped);
    let shaped_swing = shaped[done.min(shaped.len())..]
        .iter()
        .fold(0.0, |m: f64, h| m.max((h - shaped_settled).abs()));
    let crossings: Vec<f64> = d
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] * w[1] < 0.0)
        .map(|(i, w)| (i as f64 + w[0] / (w[0] - w[1])) * dt)
        .collect();
    let mut halves: Vec<f64> = crossings.windows(2).map(|w| w[1] - w[0]).take(6).collect();
    halves.sort_by(f64::total_cmp);
    let half = halves.get(halves.len() / 2).copied().unwrap_or(f64::NAN);
    // The largest swing between each pair of crossings.
    let swings: Vec<f64> = crossings
        .windows(2)
        .map(|w| {
            let (a, b) = ((w[0] / dt) as usize, ((w[1] / dt) as usize).min(d.len()));
            d[a..b].iter().fold(0.0, |m: f64, x| m.max(x.abs()))
        })
        .take(6)
        .collect();
    // Per half period the swing shrinks by e^(−ζπ/√(1−ζ²)).
    let decay = swings.windows(2).map(|w| (w[0] / w[1]).ln()).sum::<f64>()
        / swings.len().saturating_sub(1).max(1) as f64;
    let (predicted, predicted_damping) = yaw_mode(robot, f.fast_top_speed as f64);
    YawRinging {
        steps_s: f.fast_top_speed,
        half_period_ms: half * 1000.0,
        predicted_ms: predicted * 1000.0,
        damping_ratio: decay / (std::f64::consts::PI.powi(2) + decay * decay).sqrt(),
        predicted_damping,
        overshoot_deg: swings.first().copied().unwrap_or(0.0).to_degrees(),
        shaped_swing_deg: shaped_swing.to_degrees(),
        shaped_apart_steps: apart,
        settled_deg: (settled - before).to_degrees(),
    }
}

/// A posture correction, as a wheel's pulse train makes it.
#[derive(Clone, Copy)]
enum Correction {
    /// The thesis' skip: one pulse left out, its time slot kept.
    Skip,
    /// The firmware's lag: the next 8 intervals each 1/8 longer.
    Lag,
}

/// Pulse times of one wheel cruising at `rate` steps/s (reached at
/// `beta` steps/s²) for `pulses` of its slots, with a correction every
/// `every` slots in the slots `corrected`.
fn corrected_train(
    beta: f64,
    rate: f64,
    pulses: usize,
    corrected: std::ops::Range<usize>,
    every: usize,
    kind: Option<Correction>,
) -> Vec<f64> {
    let mut out = Vec::with_capacity(pulses);
    let (mut late, mut stretch) = (0.0, 0);
    let interval = 1.0 / rate;
    for (i, t) in ramp(beta, rate, 0.0).take(pulses).enumerate() {
        let due = corrected.contains(&i) && (i - corrected.start).is_multiple_of(every);
        match kind {
            Some(Correction::Skip) if due => continue,
            Some(Correction::Lag) if due => stretch = 8,
            _ => {}
        }
        if stretch > 0 {
            stretch -= 1;
            late += interval / 8.0;
        }
        out.push(t + late);
    }
    out
}

/// What a posture correction costs the body at a profile's search speed.
#[derive(Clone, Debug, Serialize)]
pub struct CorrectionCost {
    /// The search speed, steps/s.
    pub steps_s: u32,
    /// Corrections made, on alternate wheels, one every 15 steps.
    pub corrections: usize,
    /// The body's travel lost to each correction, as a share of the half
    /// step the firmware counts: made as the firmware's lag.
    pub lag_share: f64,
    /// The same made as the thesis' skip.
    pub skip_share: f64,
}

/// Cruising on an open floor at a profile's search speed for 15 s, the
/// wheels in turn fall a step behind every 15 steps, as the firmware's
/// lag and as the thesis' skip: the body's travel against an uncorrected
/// run, per correction, over the half step of the centre's travel the
/// firmware counts for each.
pub fn correction_cost(robot: &Robot, f: &FirmwareParams) -> CorrectionCost {
    let rate = f.search_speed as f64;
    let beta = f.search_accel as f64;
    let pulses = (15.0 * rate) as usize;
    let from = (rate * rate / beta) as usize + 20;
    let every = 15;
    // Measured in the cruise before the trains end, about a second after
    // the last correction.
    let last = pulses - (2.0 * rate) as usize;
    let until = (last as f64 + rate) / rate;
    let travel = |kind: Option<Correction>| {
        let trains = [0, 1]
            .map(|w| corrected_train(beta, rate, pulses, from + w * every..last, 2 * every, kind));
        let counted: usize = trains
            .iter()
            .map(|t| t.iter().filter(|&&p| p <= until).count())
            .sum();
        let [l, r] = trains.map(|t| Box::new(t.into_iter()) as Train);
        let mut rig = Rig::new(robot, l, r);
        while rig.t < until - 1e-9 {
            rig.step();
        }
        (rig.mouse.pose().x, counted)
    };
    let (none, counted_none) = travel(None);
    let share = |kind| {
        let (x, counted) = travel(Some(kind));
        let corrections = counted_none - counted;
        let half_steps = corrections as f64 * robot.step_m() / 2.0;
        ((none - x) / half_steps, corrections)
    };
    let (lag_share, corrections) = share(Correction::Lag);
    CorrectionCost {
        steps_s: f.search_speed,
        corrections,
        lag_share,
        skip_share: share(Correction::Skip).0,
    }
}

/// How far a sprinting search falls behind its steps on the open floor
/// (docs/physics.md, "A sprint's ramps slide the tyres").
#[derive(Clone, Debug, Serialize)]
pub struct SprintDrift {
    /// The turn speed each cell's sprint starts and ends at, steps/s.
    pub turn_steps_s: u32,
    /// The sprint speed each cell ramps toward, steps/s.
    pub sprint_steps_s: u32,
    /// The search's acceleration the ramps take, steps/s².
    pub accel: u32,
    /// How far behind its steps the body ended, per cell, mm (negative:
    /// ahead).
    pub behind_mm_per_cell: f64,
    /// How far both tyres slid over the cells, mm.
    pub slid_mm: f64,
}

/// Cells driven in [`sprint_drift`].
pub const SPRINT_DRIFT_CELLS: u32 = 10;

/// The most a sprinting search's cell may end behind (or ahead of) its
/// steps, mm: 15 cells of corridor with no post to fix the count (the
/// longest a 16 × 16 maze has) then stay within half the 15 mm that a
/// post's fix may move the edge.
pub const SPRINT_DRIFT_MOST_MM: f64 = 0.5;

/// A profile's sprinting search on the open floor: up to its turn speed
/// and a cell at it, then [`SPRINT_DRIFT_CELLS`] cells each ramping from
/// the turn speed toward the sprint speed and back (the firmware's own
/// legs and timer counts), and a cell at the turn speed again. The body's
/// travel from the first cell's end to the last's, both cruising at the
/// turn speed (the tyres' spring as loaded), is set against the steps
/// counted.
/// None for a profile whose search does not sprint.
pub fn sprint_drift(robot: &Robot, f: &FirmwareParams) -> Option<SprintDrift> {
    if f.search_sprint_speed == 0 {
        return None;
    }
    let cfg = robot.firmware_config(f, 180, 12.0, 1, 900.0);
    let tables = Tables::new(&cfg);
    let table = &tables.search;
    let entry = table.index_for(cfg.timer_hz, cfg.search_turn_speed);
    let top = table.index_for(cfg.timer_hz, f.search_sprint_speed as u32);
    let hz = cfg.timer_hz as f64;
    let step = robot.step_m();
    let cell_steps = (crate::physics::world::CELL_M / step).round() as u32;
    // Up from rest at the search's acceleration to the entry's speed.
    let beta = cfg.search_accel as f64;
    let rate = hz / table.count(entry) as f64;
    let mut train: Vec<f64> = ramp(beta, rate, 0.0)
        .take((rate * rate / (2.0 * beta)) as usize)
        .collect();
    let mut t = train.last().copied().unwrap_or(0.0);
    let leg = |steps: u32, top: u16| Leg {
        steps,
        forward: true,
        profile: Profile::Ramp { top, end: entry },
    };
    let mut counts = Counts::at_speed(table, table, entry);
    let mut first_cell_end = (0.0, 0);
    let legs = std::iter::once(leg(cell_steps, entry))
        .chain((0..SPRINT_DRIFT_CELLS).map(|_| leg(cell_steps, top)))
        .chain(std::iter::once(leg(cell_steps, entry)));
    for (k, l) in legs.enumerate() {
        for c in counts.leg(l) {
            t += c as f64 / hz;
            train.push(t);
        }
        if k == 0 {
            first_cell_end = (t, train.len());
        }
    }
    let (end, pulses) = (t, train.len());
    let both = |v: &Vec<f64>| Box::new(v.clone().into_iter()) as Train;
    let mut rig = Rig::new(robot, both(&train), both(&train));
    let (mut from_x, mut slid) = (None, 0.0);
    while rig.t < end - 1e-9 {
        let sample = rig.step();
        match from_x {
            None if rig.t >= first_cell_end.0 => from_x = Some(rig.mouse.pose().x),
            Some(_) => slid += sample.slid[0] + sample.slid[1],
            None => {}
        }
    }
    let travelled = rig.mouse.pose().x - from_x.unwrap_or(0.0);
    let counted = (pulses - first_cell_end.1) as f64 * step;
    Some(SprintDrift {
        turn_steps_s: cfg.search_turn_speed,
        sprint_steps_s: f.search_sprint_speed as u32,
        accel: cfg.search_accel,
        behind_mm_per_cell: (counted - travelled) * 1000.0 / SPRINT_DRIFT_CELLS as f64,
        slid_mm: slid * 1000.0,
    })
}

/// How much of the robot's limits a profile's motion uses.
#[derive(Clone, Debug, Serialize)]
pub struct ProfileLimits {
    /// The profile.
    pub name: String,
    /// The grip margin's acceleration, grip_margin·μ·g, m/s².
    pub margin_m_s2: f64,
    /// The fast run's straight acceleration, m/s².
    pub fast_accel_m_s2: f64,
    /// Lateral acceleration at the centre of a search turn, m/s².
    pub search_turn_m_s2: f64,
    /// Lateral acceleration at the centre of a fast-run turn, m/s².
    pub fast_turn_m_s2: f64,
    /// The fast-run turn speed at which a turn's centre reaches the grip
    /// margin (v² / R = grip_margin·μ·g), steps/s (the outer wheel's in the
    /// thesis' turns, the centre's in clothoids).
    pub turn_speed_at_margin: f64,
    /// Torque one motor needs to accelerate at the fast-run acceleration
    /// (half the mass's force at the wheel, and the rotor), mN·m.
    pub accel_torque_mn_m: f64,
    /// The pull-out torque at the fast-run sprint speed, mN·m.
    pub sprint_pull_out_mn_m: f64,
    /// The fastest step rate at which that torque is the grip margin's
    /// share of the pull-out torque, steps/s.
    pub top_speed_at_margin: f64,
}

/// A profile's motion against the grip margin and the pull-out curve.
pub fn profile_limits(robot: &Robot, name: &str, f: &FirmwareParams) -> ProfileLimits {
    let lateral = |steps: u32, fast: bool| robot.turn_lateral_m_s2(f, steps as f64, 180.0, fast);
    let margin = robot.grip_margin * robot.tyre_mu * G;
    // v²/R grows with the square of the wheels' speed.
    let speed_at_margin = (margin / robot.turn_lateral_m_s2(f, 1.0, 180.0, true)).sqrt();
    let a = f.fast_accel as f64 * robot.step_m();
    let wheel = robot.wheel_radius_mm / 1000.0;
    let torque = robot.mass_kg * a / 2.0 * wheel + robot.motor.rotor_inertia_kg_m2 * a / wheel;
    let motor = MotorModel::new(&robot.motor);
    // The fastest step rate (to 10 steps/s) whose pull-out torque is the
    // acceleration's torque over the grip margin.
    let top_at_margin = (0..1000)
        .map(|k| k as f64 * 10.0)
        .take_while(|&s| motor.pull_out(s) * robot.grip_margin >= torque)
        .last()
        .unwrap_or(0.0);
    ProfileLimits {
        name: name.to_string(),
        margin_m_s2: margin,
        fast_accel_m_s2: a,
        search_turn_m_s2: lateral(f.search_turn_speed, false),
        fast_turn_m_s2: lateral(f.fast_turn_speed, true),
        turn_speed_at_margin: speed_at_margin,
        accel_torque_mn_m: torque * 1000.0,
        sprint_pull_out_mn_m: motor.pull_out(f.fast_sprint_speed as f64) * 1000.0,
        top_speed_at_margin: top_at_margin,
    }
}

impl Validation {
    /// The checks that failed, each with why.
    pub fn failures(&self) -> Vec<String> {
        let mut out = Vec::new();
        for c in &self.circles {
            if c.lateral_mu_g < 0.5 && c.error.abs() > 0.02 {
                out.push(format!(
                    "turn radius at wheels {:?} m/s: {:.4} m against {:.4} m kinematic ({:+.1} %)",
                    c.wheels_m_s,
                    c.twin_m,
                    c.kinematic_m,
                    c.error * 100.0
                ));
            }
        }
        let onset = &self.lateral;
        let off = (onset.onset_mu_g - onset.predicted_mu_g).abs();
        if off.is_nan() || off > FORMULA_MU_G {
            out.push(format!(
                "lateral slip began at {:.3} μ·g, not within {FORMULA_MU_G} of the rigid-body {:.3}",
                onset.onset_mu_g, onset.predicted_mu_g
            ));
        }
        for l in &self.launches {
            let must_hold = l.commanded_mu_g <= l.limit_mu_g - HOLDS_BELOW_MU_G;
            let must_spin = l.commanded_mu_g >= l.limit_mu_g + 0.2;
            if (must_hold && l.slipped) || (must_spin && !l.slipped) {
                out.push(format!(
                    "launch at {:.2} μ·g: wheels {} (peak slip {:.4} m/s)",
                    l.commanded_mu_g,
                    if l.slipped { "slipped" } else { "held" },
                    l.peak_slip_m_s
                ));
            }
            let off = (l.body_mu_g - l.limit_mu_g).abs();
            if must_spin && (off.is_nan() || off > FORMULA_MU_G) {
                out.push(format!(
                    "launch at {:.2} μ·g: the body reached {:.3} μ·g, not within {FORMULA_MU_G} of the rigid-body traction limit {:.3}",
                    l.commanded_mu_g, l.body_mu_g, l.limit_mu_g
                ));
            }
        }
        for (i, s) in self.step_trains.iter().enumerate() {
            let should_lose = i == 0;
            if (s.lost_steps > 0) != should_lose {
                out.push(format!("{}: {} steps lost", s.name, s.lost_steps));
            }
        }
        for (name, r) in &self.ringing {
            let off = r.half_period_ms / r.predicted_ms - 1.0;
            if off.is_nan() || off.abs() > 0.1 {
                out.push(format!(
                    "{name} profile: the yaw rings with a half period of {:.1} ms at {} steps/s, not within 10 % of first principles' {:.1} ms",
                    r.half_period_ms, r.steps_s, r.predicted_ms
                ));
            }
            let off = r.damping_ratio / r.predicted_damping - 1.0;
            if off.is_nan() || off.abs() > 0.15 {
                out.push(format!(
                    "{name} profile: the yaw ringing's damping ratio is {:.3}, not within 15 % of first principles' {:.3}",
                    r.damping_ratio, r.predicted_damping
                ));
            }
            if r.shaped_swing_deg.is_nan() || r.shaped_swing_deg >= r.overshoot_deg / 4.0 {
                out.push(format!(
                    "{name} profile: a shaped correction leaves the yaw swinging {:.2}°, not under a quarter of the unshaped one's {:.2}° (its halves {} steps apart; the twin's half period is {:.1} ms)",
                    r.shaped_swing_deg, r.overshoot_deg, r.shaped_apart_steps, r.half_period_ms
                ));
            }
        }
        for ((name, r), (_, fine)) in self.ringing.iter().zip(&self.ringing_fine) {
            let (damping, half) = (
                r.damping_ratio / fine.damping_ratio - 1.0,
                r.half_period_ms / fine.half_period_ms - 1.0,
            );
            if damping.is_nan() || half.is_nan() || damping.abs() > 0.1 || half.abs() > 0.02 {
                out.push(format!(
                    "{name} profile: with sub-steps of {:.3} ms the yaw rings with damping ratio {:.3} and half period {:.1} ms, against {:.3} and {:.1} ms with an eighth of them: the sub-step is too coarse",
                    ROTOR_DT * 1e3,
                    r.damping_ratio,
                    r.half_period_ms,
                    fine.damping_ratio,
                    fine.half_period_ms
                ));
            }
        }
        for (name, turn, a) in &self.arcs {
            let Some(predicted) = a.predicted_mu_g else {
                continue;
            };
            let off = a.peak_lateral_mu_g / predicted - 1.0;
            if off.is_nan() || off.abs() > TURN_PEAK_TOLERANCE {
                out.push(format!(
                    "{name} profile: the {} clothoid's lateral acceleration peaks at {:.3} μ·g, not within {:.0} % of first principles' {predicted:.3} (v²/R {:.3} and its ramp's overshoot on the yaw mode)",
                    if *turn == TurnOf::Search { "search's" } else { "fast runs'" },
                    a.peak_lateral_mu_g,
                    TURN_PEAK_TOLERANCE * 100.0,
                    a.nominal_mu_g
                ));
            }
        }
        for (name, c) in &self.corrections {
            if c.lag_share.is_nan() || (c.lag_share - 1.0).abs() > 0.1 {
                out.push(format!(
                    "{name} profile: a posture correction at {} steps/s moves the body {:.2} of the half step the firmware counts, not within 10 %",
                    c.steps_s, c.lag_share
                ));
            }
        }
        for (name, d) in &self.sprints {
            if d.behind_mm_per_cell.is_nan() || d.behind_mm_per_cell.abs() > SPRINT_DRIFT_MOST_MM {
                out.push(format!(
                    "{name} profile: a sprinting search's cell ends {:.2} mm behind its steps, not within {SPRINT_DRIFT_MOST_MM} mm",
                    d.behind_mm_per_cell
                ));
            }
        }
        out
    }
}

/// Runs every check on a robot.
pub fn validate(robot: &Robot) -> Validation {
    let circles = TABLE_4_4
        .iter()
        .map(|&(w, _)| w)
        .chain(CIRCLES)
        .map(|w| circle(robot, w))
        .collect();
    let mut step_trains = vec![overdrive(robot, 20_000.0, 3000.0)];
    for (name, profile) in &robot.profiles {
        step_trains.extend(firmware_ramps(robot, name, profile));
    }
    Validation {
        circles,
        lateral: lateral_slip(robot),
        launches: [0.5, 0.6, 0.7, 0.8, 0.9, 1.3]
            .iter()
            .map(|&g| launch(robot, g))
            .collect(),
        step_trains,
        arcs: robot
            .profiles
            .iter()
            .flat_map(|(name, p)| {
                [TurnOf::Search, TurnOf::FastRun]
                    .map(|turn| (name.clone(), turn, arc_offset(robot, p, turn)))
            })
            .collect(),
        limits: robot
            .profiles
            .iter()
            .map(|(name, p)| profile_limits(robot, name, p))
            .collect(),
        ringing: robot
            .profiles
            .iter()
            .map(|(name, p)| (name.clone(), yaw_ringing(robot, p)))
            .collect(),
        ringing_fine: robot
            .profiles
            .iter()
            .map(|(name, p)| (name.clone(), yaw_ringing_at(robot, p, ROTOR_DT / 8.0)))
            .collect(),
        corrections: robot
            .profiles
            .iter()
            .map(|(name, p)| (name.clone(), correction_cost(robot, p)))
            .collect(),
        sprints: robot
            .profiles
            .iter()
            .filter_map(|(name, p)| Some((name.clone(), sprint_drift(robot, p)?)))
            .collect(),
    }
}
