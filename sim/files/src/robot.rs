//! The robot description (`scenes/robots/*.ron`): body, tyres, steppers, IR
//! sensors and the firmware's build constants, every value with its unit.
//!
//! Body frame: origin at the midpoint of the wheel axle, x forward, y to the
//! left, millimetres and degrees unless a field's name says otherwise.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::profiles::Profiles;
use crate::ron_file::{self, RonError};

/// Standard gravity, m/s².
pub const G: f64 = 9.806_65;

/// A whole robot.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// Name for reports.
    pub name: String,
    /// Total mass, kg.
    pub mass_kg: f64,
    /// Moment of inertia about the vertical axis through the centre of
    /// mass, kg·m².
    pub yaw_inertia_kg_m2: f64,
    /// Centre of mass ahead of the axle midpoint, mm.
    pub com_ahead_mm: f64,
    /// Chassis outline, a convex polygon in the body frame, mm.
    pub outline_mm: Vec<(f64, f64)>,
    /// Wheel radius, mm.
    pub wheel_radius_mm: f64,
    /// Distance between the two tyres' contact lines, mm.
    pub track_mm: f64,
    /// Height of the centre of mass above the floor, mm: acceleration,
    /// braking and turns move the load between the wheels and skids by it.
    pub com_height_mm: f64,
    /// Skid contact points in the body frame, mm: at most one ahead of the
    /// axle and one behind it. The mouse rests on its wheels and the skid
    /// on the side its centre of mass (or its acceleration) tips it to.
    pub skids_mm: Vec<(f64, f64)>,
    /// Tyre–floor friction coefficient (thesis: μ ≈ 0.7).
    pub tyre_mu: f64,
    /// Shear stiffness of a tyre's contact patch, N/m (both directions).
    pub tyre_stiffness_n_m: f64,
    /// Shear damping of a tyre's contact patch, N·s/m.
    pub tyre_damping_n_s_m: f64,
    /// Skid–floor friction coefficient.
    pub skid_mu: f64,
    /// Slip speed of a sliding tyre above which a report says "the wheel
    /// slips", m/s.
    pub slip_threshold_m_s: f64,
    /// The two drive motors (identical).
    pub motor: Stepper,
    /// Timer clock of the motor timers, Hz; the MCU's system clock too.
    pub timer_hz: u32,
    /// What the MCU's work costs in clock cycles.
    pub mcu: Mcu,
    /// The five IR sensors and their receivers.
    pub ir: Ir,
    /// The firmware's speed, turn and acceleration choices, by name (a
    /// scene picks one): `thesis` drives as the thesis did. A profile may
    /// name a `base` profile and only the fields it changes.
    pub profiles: Profiles,
    /// Largest share of μ·g the firmware's accelerations may use.
    pub grip_margin: f64,
}

/// The MCU's time model: clock cycles per unit of the work the firmware
/// counts ([`firmware_core::Work`]), and per interrupt.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Mcu {
    /// One flood level over one maze row.
    pub cycles_per_row: u32,
    /// One cell handled alone (a flood's wall scan or step write, a time
    /// plan's scan).
    pub cycles_per_cell: u32,
    /// One straight's time in a time plan (64-bit divisions and square
    /// root in software).
    pub cycles_per_straight: u32,
    /// A main-loop pass that decides (the brain's sensing, marks and
    /// strategy, the moves queued), beyond the counted work.
    pub cycles_per_pass: u32,
    /// One motor timer interrupt.
    pub cycles_per_timer_isr: u32,
    /// One IR interrupt.
    pub cycles_per_ir_isr: u32,
}

impl Mcu {
    /// The cycles `work` takes, with one pass's overhead.
    pub fn cycles(&self, work: firmware_core::Work) -> u64 {
        self.cycles_per_pass as u64
            + work.rows as u64 * self.cycles_per_row as u64
            + work.cells as u64 * self.cycles_per_cell as u64
            + work.straights as u64 * self.cycles_per_straight as u64
    }
}

/// A stepper motor with its wheel.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Stepper {
    /// Full-step angle, degrees (1.8° for a 200-step hybrid).
    pub step_angle_deg: f64,
    /// Rotor plus wheel inertia, kg·m².
    pub rotor_inertia_kg_m2: f64,
    /// Pull-out torque against step rate: (steps/s, mN·m), the first at 0
    /// steps/s being the holding torque; linear between points.
    pub pull_out: Vec<(f64, f64)>,
    /// Viscous (back-EMF) damping of the rotor against the field, mN·m·s/rad.
    pub damping_mn_m_s: f64,
}

/// The IR sensors.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Ir {
    /// Standard deviation of the distance the receiver effectively judges,
    /// mm (thesis table 4.1).
    pub noise_mm: f64,
    /// Modulation period, µs (thesis §1): each receiver's LED bursts once
    /// per period, at the one setting the firmware asked for.
    pub period_us: u32,
    /// From a burst's start to the IR interrupt that reads the receivers'
    /// outputs, µs (less than the period).
    pub latency_us: u32,
    /// U1 to U5 in order: left, front-left, front, front-right, right.
    pub sensors: Vec<Sensor>,
}

/// One emitter–receiver pair.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Sensor {
    /// Name (U1 … U5).
    pub name: String,
    /// Position in the body frame, mm.
    pub at_mm: (f64, f64),
    /// Beam direction, degrees from forward, positive to the left.
    pub angle_deg: f64,
    /// Longest distance the ray is cast, mm.
    pub range_mm: f64,
    /// Detection distances of the receiver's settings, mm: bit k of the
    /// code is set when the wall is nearer than `thresholds_mm[k]`.
    pub thresholds_mm: Vec<f64>,
}

/// The firmware's build constants that are choices, not geometry.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FirmwareParams {
    /// Search acceleration, steps/s² (thesis β = 1000).
    pub search_accel: u32,
    /// Search speed on straights, steps/s.
    pub search_speed: u32,
    /// Search speed into and in turns, steps/s: the outer wheel's in the
    /// thesis' turns, the centre's in clothoids (the lead-in slows to it).
    pub search_turn_speed: u32,
    /// The search's sprint speed, steps/s (absent or 0: its straights
    /// cruise at `search_speed`): each cell's straight ramps up toward it
    /// from the edge and back down to `search_turn_speed` at the next.
    #[serde(default)]
    pub search_sprint_speed: u16,
    /// Search speed into and in a continuous turn right after another (a
    /// staircase's), steps/s (absent or 0: `search_turn_speed`; at most
    /// that). A guarded search turns every turn so.
    #[serde(default)]
    pub search_stair_turn_speed: u16,
    /// The straight before and after a staircase turn's arc in the search,
    /// mm (absent: `turn_straight_mm`).
    #[serde(default)]
    pub search_stair_turn_straight_mm: Option<f64>,
    /// Fast-run acceleration, steps/s².
    pub fast_accel: u32,
    /// Fast-run top speed, steps/s.
    pub fast_top_speed: u32,
    /// Fast-run speed of a straight that still cruises a cell at it,
    /// steps/s, at least `fast_top_speed` (shorter straights top out at
    /// that).
    pub fast_sprint_speed: u32,
    /// Fast-run speed into and in turns, steps/s: the outer wheel's in
    /// the thesis' turns, the centre's in clothoids.
    pub fast_turn_speed: u32,
    /// Fast-run speed into and in a staircase's turns (less than a cell of
    /// straight before or after the turn), steps/s, at most
    /// `fast_turn_speed`.
    pub fast_stair_turn_speed: u32,
    /// Pivot peak wheel speed, steps/s.
    pub pivot_speed: u32,
    /// Straight before and after a search turn's arc, mm (the arc's
    /// radius is half a cell less this).
    pub turn_straight_mm: f64,
    /// `turn_straight_mm` for fast-run turns (absent: the same).
    #[serde(default)]
    pub fast_turn_straight_mm: Option<f64>,
    /// Turn calibration: the arc drawn in by this much, mm (the twin's
    /// open-floor arc ends this far outside its line).
    pub turn_inset_mm: f64,
    /// Turn calibration: the straight after an arc this much longer, mm
    /// (the arc ends this far behind).
    pub turn_lag_mm: f64,
    /// `turn_inset_mm` for fast-run turns (their speed, the fast table);
    /// negative when the uncalibrated arc ends inside its line.
    pub fast_turn_inset_mm: f64,
    /// `turn_lag_mm` for fast-run turns.
    pub fast_turn_lag_mm: f64,
    /// The search's continuous turns as clothoids at the straight's speed,
    /// the wheels parting at constant acceleration over the body's yaw
    /// period (false, the default: the thesis' turn, the outer wheel at
    /// speed and the inner one slowed).
    #[serde(default)]
    pub search_clothoid_turns: bool,
    /// The fast runs' continuous turns as clothoids.
    #[serde(default)]
    pub fast_clothoid_turns: bool,
    /// Continuous 90° turns in the search (false: stop, pivot, go).
    pub search_continuous_turns: bool,
    /// Continuous 90° turns in fast runs.
    pub fast_continuous_turns: bool,
    /// Fast runs correct their posture on a straight's way up as well as
    /// at its top, and sprint without a cell of cruise (docs/physics.md,
    /// "Corrections on the ramp").
    pub fast_ramp_corrections: bool,
    /// The share of the side receivers' readings of the walls the search
    /// found that may miss them (a dropout reads no wall) before the fast
    /// runs are guarded: corrections only while cruising, the step gap
    /// alone, sprints to `guarded_sprint_speed` only as far as a cell of
    /// cruise is left (docs/faults.md, "The dropout guard"). 0: never.
    #[serde(default)]
    pub dropout_guard: f64,
    /// A guarded fast run's sprint speed, steps/s.
    #[serde(default)]
    pub guarded_sprint_speed: u16,
    /// Fewest steps between two posture corrections.
    pub posture_gap: u16,
    /// Shortest time between two posture corrections, ms (0: the steps
    /// alone; at speed it is longer than `posture_gap`'s steps).
    pub posture_gap_ms: f64,
    /// Half the period of the body's yaw ringing on its tyres and motors,
    /// ms (`mousetwin validate` measures it): posture corrections at speed
    /// come in two halves this far apart; 0 makes them whole.
    pub yaw_half_period_ms: f64,
    /// Time kept in hand to start a fast run, s.
    pub reserve_s: f64,
}

impl FirmwareParams {
    /// The straight before and after a turn's arc, mm: a fast run's if
    /// `fast`, else the search's.
    pub fn turn_straight(&self, fast: bool) -> f64 {
        match (fast, self.fast_turn_straight_mm) {
            (true, Some(mm)) => mm,
            _ => self.turn_straight_mm,
        }
    }
}

impl Robot {
    /// Reads and checks a robot file.
    pub fn read(path: &Path) -> Result<Robot, RonError> {
        let text = ron_file::read_text(path)?;
        Robot::parse(path, &text)
    }

    /// Parses and checks robot text; `path` names it in errors.
    pub fn parse(path: &Path, text: &str) -> Result<Robot, RonError> {
        let robot: Robot = ron_file::parse(path, text).map_err(|e| at_profile(e, text))?;
        robot
            .check()
            .map_err(|(field, expected)| RonError::field(path, text, field, expected))?;
        Ok(robot)
    }

    /// Wheel travel per full step, m.
    pub fn step_m(&self) -> f64 {
        self.motor.step_angle_deg.to_radians() * self.wheel_radius_mm / 1000.0
    }

    /// Where the front sensor (U3) is in its cell when the mouse rests at
    /// the cell's centre: the wall distance it then reads, mm.
    fn front_stop_mm(&self, cell_mm: f64, wall_mm: f64) -> f64 {
        cell_mm / 2.0 - wall_mm / 2.0 - self.ir.sensors[2].at_mm.0
    }

    /// The firmware's constants for this robot, a maze pitch, the runs
    /// (search trips, fast runs) and a time limit.
    pub fn firmware_config(
        &self,
        f: &FirmwareParams,
        cell_mm: u32,
        wall_mm: f64,
        fast_runs: u8,
        time_limit_s: f64,
    ) -> firmware_core::Config {
        let front = &self.ir.sensors[2].thresholds_mm;
        let stop = self.front_stop_mm(cell_mm as f64, wall_mm);
        let align_mm = (front[3] - stop).max(0.0);
        // At a cell's entry edge the front wall closing it is a cell away.
        let edge =
            |level: f64| ((level - (stop + cell_mm as f64 / 2.0)).max(0.0) * 1000.0).round() as u32;
        // The side sensors (U1, U5) look square across: a post's faces are
        // half a wall either side of the cell edge.
        let side_ahead = self.ir.sensors[0].at_mm.0;
        // Checked to 0–40 mm (`check_profile`); µm in a u16.
        let straight_um = |fast| (f.turn_straight(fast).clamp(0.0, 40.0) * 1000.0).round() as u16;
        firmware_core::Config {
            timer_hz: self.timer_hz,
            step_nm: (self.step_m() * 1e9).round() as u32,
            track_um: (self.track_mm * 1000.0).round() as u32,
            cell_mm,
            search_accel: f.search_accel,
            search_speed: f.search_speed,
            search_turn_speed: f.search_turn_speed,
            search_sprint_speed: f.search_sprint_speed,
            search_stair_turn_speed: f.search_stair_turn_speed,
            search_stair_turn_straight_um: (f
                .search_stair_turn_straight_mm
                .unwrap_or(0.0)
                .clamp(0.0, 40.0)
                * 1000.0)
                .round() as u16,
            fast_accel: f.fast_accel,
            fast_top_speed: f.fast_top_speed,
            fast_sprint_speed: f.fast_sprint_speed,
            fast_turn_speed: f.fast_turn_speed,
            fast_stair_turn_speed: f.fast_stair_turn_speed,
            pivot_speed: f.pivot_speed,
            turn_straight_um: straight_um(false),
            fast_turn_straight_um: straight_um(true),
            // Checked to ±10 and 0–20 mm (`check_profile`): µm in an
            // i16 and a u16.
            turn_inset_um: (f.turn_inset_mm * 1000.0).round() as i16,
            turn_lag_um: (f.turn_lag_mm * 1000.0).round() as u16,
            fast_turn_inset_um: (f.fast_turn_inset_mm * 1000.0).round() as i16,
            fast_turn_lag_um: (f.fast_turn_lag_mm * 1000.0).round() as u16,
            search_clothoid_turns: f.search_clothoid_turns,
            fast_clothoid_turns: f.fast_clothoid_turns,
            search_continuous_turns: f.search_continuous_turns,
            fast_continuous_turns: f.fast_continuous_turns,
            fast_ramp_corrections: f.fast_ramp_corrections,
            dropout_guard_permille: (f.dropout_guard * 1000.0).round() as u16,
            guarded_sprint_speed: f.guarded_sprint_speed,
            align_um: (align_mm * 1000.0).round() as u32,
            edge_at_front_um: edge(front[1]),
            fast_edge_at_front_um: edge(front[2]),
            edge_at_wall_end_um: ((side_ahead - wall_mm / 2.0) * 1000.0).round().max(0.0) as u32,
            edge_at_wall_start_um: ((side_ahead + wall_mm / 2.0) * 1000.0).round().max(0.0) as u32,
            posture_gap: f.posture_gap,
            posture_gap_us: (f.posture_gap_ms * 1000.0).round() as u32,
            yaw_half_period_us: (f.yaw_half_period_ms * 1000.0).round() as u32,
            reserve_ms: (f.reserve_s * 1000.0).round() as u32,
            fast_runs,
            time_limit_ms: (time_limit_s * 1000.0).round() as u32,
        }
    }

    /// The peak accelerations profile `f` asks for in a maze of `cell_mm`
    /// pitch, m/s²: (straight, lateral in a turn).
    pub fn planned_accelerations(&self, f: &FirmwareParams, cell_mm: f64) -> (f64, f64) {
        let straight = f.fast_accel.max(f.search_accel) as f64 * self.step_m();
        let lateral = self
            .turn_lateral_m_s2(f, f.search_turn_speed as f64, cell_mm, false)
            .max(self.turn_lateral_m_s2(f, f.fast_turn_speed as f64, cell_mm, true));
        (straight, lateral)
    }

    /// The lateral acceleration v²/R at the axle midpoint of profile `f`'s
    /// continuous turn (a fast run's if `fast`, else the search's; radius
    /// half a cell less its straights) at a turn speed of `steps_s` (the
    /// outer wheel's in the thesis' turns, the centre's in clothoids), in
    /// a maze of `cell_mm` pitch, m/s².
    pub fn turn_lateral_m_s2(
        &self,
        f: &FirmwareParams,
        steps_s: f64,
        cell_mm: f64,
        fast: bool,
    ) -> f64 {
        let clothoid = if fast {
            f.fast_clothoid_turns
        } else {
            f.search_clothoid_turns
        };
        let r = (cell_mm / 2.0 - f.turn_straight(fast)) / 1000.0;
        let centre = if clothoid {
            steps_s * self.step_m()
        } else {
            steps_s * self.step_m() * r / (r + self.track_mm / 2000.0)
        };
        centre * centre / r
    }

    /// The first field that breaks a rule, with what was expected.
    fn check(&self) -> Result<(), (&'static str, String)> {
        self.check_numbers()?;
        self.check_body()?;
        self.check_sensors()?;
        self.check_firmware()
    }

    /// Physical quantities: positive, or zero or more.
    fn check_numbers(&self) -> Result<(), (&'static str, String)> {
        let positive = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err((name, format!("a positive number, got {v}")))
            }
        };
        positive("mass_kg", self.mass_kg)?;
        positive("yaw_inertia_kg_m2", self.yaw_inertia_kg_m2)?;
        positive("wheel_radius_mm", self.wheel_radius_mm)?;
        positive("track_mm", self.track_mm)?;
        positive("tyre_mu", self.tyre_mu)?;
        positive("slip_threshold_m_s", self.slip_threshold_m_s)?;
        positive("tyre_stiffness_n_m", self.tyre_stiffness_n_m)?;
        positive("step_angle_deg", self.motor.step_angle_deg)?;
        positive("rotor_inertia_kg_m2", self.motor.rotor_inertia_kg_m2)?;
        positive("grip_margin", self.grip_margin)?;
        let at_least_zero = |name: &'static str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err((name, format!("zero or more, got {v}")))
            }
        };
        at_least_zero("noise_mm", self.ir.noise_mm)?;
        at_least_zero("skid_mu", self.skid_mu)?;
        at_least_zero("tyre_damping_n_s_m", self.tyre_damping_n_s_m)?;
        at_least_zero("damping_mn_m_s", self.motor.damping_mn_m_s)?;
        at_least_zero("com_ahead_mm", self.com_ahead_mm.abs())?;
        at_least_zero("com_height_mm", self.com_height_mm)
    }

    /// The body: its skids, outline, motor curve, clocks.
    fn check_body(&self) -> Result<(), (&'static str, String)> {
        let (ahead, behind) = (
            self.skids_mm.iter().filter(|s| s.0 > 0.0).count(),
            self.skids_mm.iter().filter(|s| s.0 < 0.0).count(),
        );
        if ahead > 1 || behind > 1 || ahead + behind != self.skids_mm.len() {
            return Err((
                "skids_mm",
                "at most one skid ahead of the axle and one behind it, none on it".into(),
            ));
        }
        if self.com_ahead_mm != 0.0
            && !self.skids_mm.iter().any(|s| {
                s.0.signum() == self.com_ahead_mm.signum() && s.0.abs() > self.com_ahead_mm.abs()
            })
        {
            return Err((
                "skids_mm",
                "a skid beyond the centre of mass (com_ahead_mm) to carry its share".into(),
            ));
        }
        if self.outline_mm.len() < 3 || !convex(&self.outline_mm) {
            return Err((
                "outline_mm",
                "a convex polygon of 3 or more points, counter-clockwise".into(),
            ));
        }
        let po = &self.motor.pull_out;
        if po.is_empty() || po[0].0 != 0.0 || po.windows(2).any(|w| w[1].0 <= w[0].0) {
            return Err((
                "pull_out",
                "(steps/s, mN·m) points from 0 steps/s with rising speeds".into(),
            ));
        }
        if po.iter().any(|p| p.1.is_nan() || p.1 < 0.0) {
            return Err(("pull_out", "torques of zero or more".into()));
        }
        if self.ir.latency_us >= self.ir.period_us {
            return Err((
                "latency_us",
                format!("less than the period ({} µs)", self.ir.period_us),
            ));
        }
        if self.timer_hz == 0 {
            return Err(("timer_hz", "a clock above 0 Hz".into()));
        }
        if self.ir.period_us == 0 {
            return Err(("period_us", "a sample period above 0 µs".into()));
        }
        Ok(())
    }

    /// The five IR sensors' thresholds and ranges.
    fn check_sensors(&self) -> Result<(), (&'static str, String)> {
        let bits = [2usize, 1, 4, 1, 2];
        if self.ir.sensors.len() != 5 {
            return Err(("sensors", "five sensors, U1 to U5".into()));
        }
        for (s, bits) in self.ir.sensors.iter().zip(bits) {
            let t = &s.thresholds_mm;
            if t.len() != bits || t.windows(2).any(|w| w[1] >= w[0]) || t.iter().any(|&v| v <= 0.0)
            {
                return Err((
                    "thresholds_mm",
                    format!(
                        "{} falling positive distances for {} (sides 2, diagonals 1, front 4)",
                        bits, s.name
                    ),
                ));
            }
            if s.range_mm.is_nan() || s.range_mm < t[0] {
                return Err((
                    "range_mm",
                    format!("a range of at least {} mm for {}", t[0], s.name),
                ));
            }
        }
        Ok(())
    }

    /// Every profile's speeds, turn geometry and accelerations (inside the
    /// grip margin).
    fn check_firmware(&self) -> Result<(), (&'static str, String)> {
        if self.profiles.is_empty() {
            return Err(("profiles", "at least one firmware profile".into()));
        }
        for (name, f) in &self.profiles {
            self.check_profile(f)
                .map_err(|(field, e)| (field, format!("{e} (profile {name})")))?;
        }
        Ok(())
    }

    /// One profile's speeds, turn geometry and accelerations.
    fn check_profile(&self, f: &FirmwareParams) -> Result<(), (&'static str, String)> {
        if [
            f.search_accel,
            f.search_speed,
            f.search_turn_speed,
            f.fast_accel,
            f.fast_top_speed,
            f.fast_sprint_speed,
            f.fast_turn_speed,
            f.fast_stair_turn_speed,
            f.pivot_speed,
        ]
        .contains(&0)
        {
            return Err(("profiles", "speeds and accelerations above 0".into()));
        }
        if f.fast_stair_turn_speed > f.fast_turn_speed {
            return Err(("fast_stair_turn_speed", "at most fast_turn_speed".into()));
        }
        if f.fast_sprint_speed < f.fast_top_speed {
            return Err(("fast_sprint_speed", "at least fast_top_speed".into()));
        }
        if f.search_sprint_speed > 0 && (f.search_sprint_speed as u32) < f.search_turn_speed {
            return Err((
                "search_sprint_speed",
                "0 or at least search_turn_speed".into(),
            ));
        }
        if f.search_stair_turn_speed as u32 > f.search_turn_speed {
            return Err((
                "search_stair_turn_speed",
                "at most search_turn_speed".into(),
            ));
        }
        if self.track_mm >= 180.0 {
            return Err(("track_mm", "a track narrower than a cell".into()));
        }
        for (name, v) in [
            ("turn_straight_mm", f.turn_straight(false)),
            ("fast_turn_straight_mm", f.turn_straight(true)),
            (
                "search_stair_turn_straight_mm",
                f.search_stair_turn_straight_mm.unwrap_or(0.0),
            ),
        ] {
            if !(0.0..=40.0).contains(&v) || self.track_mm / 2.0 + v >= 90.0 {
                return Err((
                    name,
                    "0 to 40 mm, leaving the inner wheel a turn radius above 0".into(),
                ));
            }
        }
        for (name, v) in [
            ("turn_inset_mm", f.turn_inset_mm),
            ("fast_turn_inset_mm", f.fast_turn_inset_mm),
        ] {
            if !(-10.0..=10.0).contains(&v) {
                return Err((name, format!("a calibration within ±10 mm, got {v}")));
            }
        }
        for (name, v) in [
            ("turn_lag_mm", f.turn_lag_mm),
            ("fast_turn_lag_mm", f.fast_turn_lag_mm),
        ] {
            if !(0.0..=20.0).contains(&v) {
                return Err((name, format!("a calibration of 0 to 20 mm, got {v}")));
            }
        }
        if !(0.0..1.0).contains(&f.dropout_guard) {
            return Err((
                "dropout_guard",
                format!("a share from 0 (off) to below 1, got {}", f.dropout_guard),
            ));
        }
        if f.dropout_guard > 0.0 && (f.guarded_sprint_speed as u32) < f.fast_top_speed {
            return Err((
                "guarded_sprint_speed",
                "at least fast_top_speed when dropout_guard is on".into(),
            ));
        }
        if !(0.0..=1000.0).contains(&f.posture_gap_ms) {
            return Err((
                "posture_gap_ms",
                format!("0 to 1000 ms, got {}", f.posture_gap_ms),
            ));
        }
        if !(0.0..=1000.0).contains(&f.yaw_half_period_ms) {
            return Err((
                "yaw_half_period_ms",
                format!("0 (unshaped) to 1000 ms, got {}", f.yaw_half_period_ms),
            ));
        }
        let (straight, lateral) = self.planned_accelerations(f, 180.0);
        let limit = self.grip_margin * self.tyre_mu * G;
        if straight > limit || lateral > limit {
            return Err((
                "profiles",
                format!(
                    "accelerations within grip_margin·μ·g = {limit:.2} m/s², \
                     got {straight:.2} m/s² on straights and {lateral:.2} m/s² in turns"
                ),
            ));
        }
        Ok(())
    }
}

/// Whether the points make a convex, counter-clockwise polygon.
fn convex(p: &[(f64, f64)]) -> bool {
    (0..p.len()).all(|i| {
        let (a, b, c) = (p[i], p[(i + 1) % p.len()], p[(i + 2) % p.len()]);
        (b.0 - a.0) * (c.1 - b.1) - (b.1 - a.1) * (c.0 - b.0) > 0.0
    })
}

/// A profile's error ("profile `NAME`: …", raised once the profiles are
/// read, so RON places it where they end) placed at the line that names
/// that profile (`"NAME": (`).
fn at_profile(e: RonError, text: &str) -> RonError {
    let RonError::Syntax {
        file,
        line,
        column,
        message,
    } = e
    else {
        return e;
    };
    let named = message
        .strip_prefix("profile `")
        .and_then(|rest| rest.split_once('`'))
        .and_then(|(name, _)| ron_file::line_of(text, &format!("\"{name}\"")));
    let (line, column) = named.map_or((line, column), |l| (l, 1));
    RonError::Syntax {
        file,
        line,
        column,
        message,
    }
}
