//! `mousetwin validate`: a robot's physics against first principles.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use mousetwin::physics::mouse::ROTOR_DT;
use mousetwin::robot::Robot;
use mousetwin::scene;
use mousetwin::study::physics_checks::{
    self, SPRINT_DRIFT_CELLS, SPRINT_DRIFT_MOST_MM, TurnOf, Validation,
};

/// Check a robot's physics against first principles (turn radius, lateral
/// and longitudinal slip, lost steps).
#[derive(clap::Args)]
pub struct Validate {
    /// Robot file (default: the built-in thesis-stepper robot).
    robot: Option<PathBuf>,
    /// Print the results as JSON.
    #[arg(long)]
    json: bool,
}

impl Validate {
    /// Runs the command: exits non-zero when a check fails.
    pub fn run(self) -> Result<ExitCode> {
        let robot = match &self.robot {
            Some(p) => Robot::read(p)?,
            None => scene::builtin().robot,
        };
        let v = physics_checks::validate(&robot);
        let failures = v.failures();
        if self.json {
            println!("{}", serde_json::to_string_pretty(&v)?);
        } else {
            print_checks(&robot, &v, &failures);
        }
        Ok(if failures.is_empty() {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        })
    }
}

/// The checks, one numbered block each, then the failures.
fn print_checks(robot: &Robot, v: &Validation, failures: &[String]) {
    println!("robot: {}", robot.name);
    println!(
        "1. turn radius (axle midpoint), kinematic R = (b/2)(vR+vL)/(vR-vL), b = {} mm",
        robot.track_mm
    );
    println!(
        "   {:>14} {:>12} {:>10} {:>8} {:>8} {:>12}",
        "wheels cm/s", "kinematic m", "twin m", "diff", "v²/R/μg", "thesis m"
    );
    for c in &v.circles {
        println!(
            "   {:>14} {:>12.4} {:>10.4} {:>+7.2}% {:>8.3} {:>12}",
            format!(
                "({:.0}, {:.0})",
                c.wheels_m_s.0 * 100.0,
                c.wheels_m_s.1 * 100.0
            ),
            c.kinematic_m,
            c.twin_m,
            c.error * 100.0,
            c.lateral_mu_g,
            c.thesis_m.map_or("-".into(), |r| format!("{r:.3}"))
        );
    }
    println!(
        "2. lateral slip on a {:.2} m circle began at {:.3} μ·g (rigid-body weight transfer: {:.3}, the inner wheel's friction circle full)",
        v.lateral.radius_m, v.lateral.onset_mu_g, v.lateral.predicted_mu_g
    );
    for l in &v.launches {
        println!(
            "3. launch at {:.2} μ·g: body {:.3} μ·g (rigid-body traction limit {:.3}), tyres slid {:.1} mm (longest slide {:.0} ms): {}",
            l.commanded_mu_g,
            l.body_mu_g,
            l.limit_mu_g,
            l.slid_m * 1000.0,
            l.longest_slide_s * 1000.0,
            if l.slipped { "wheels spin" } else { "no slip" }
        );
    }
    for s in &v.step_trains {
        println!("4. {}: {} steps lost", s.name, s.lost_steps);
    }
    for (name, turn, arc) in &v.arcs {
        let p = &robot.profiles[name];
        let (what, clothoid, inset, lag) = match turn {
            TurnOf::Search => (
                "search",
                p.search_clothoid_turns,
                ("turn_inset_mm", p.turn_inset_mm),
                ("turn_lag_mm", p.turn_lag_mm),
            ),
            TurnOf::FastRun => (
                "fast-run",
                p.fast_clothoid_turns,
                ("fast_turn_inset_mm", p.fast_turn_inset_mm),
                ("fast_turn_lag_mm", p.fast_turn_lag_mm),
            ),
        };
        println!(
            "turn calibration, {name} profile: a {what} {} ends {:.1} mm outside and {:.1} mm behind its kinematic end, {:.2}° short, the heading swinging ±{:.2}° from 0.05 s after the arc, the tyres sliding {:.2} mm, the lateral acceleration peaking at {:.3} μ·g{} (robot file: {} {}, {} {})",
            if clothoid { "clothoid" } else { "arc" },
            arc.outside_mm,
            arc.behind_mm,
            arc.under_deg,
            arc.swing_deg,
            arc.slid_mm,
            arc.peak_lateral_mu_g,
            match arc.predicted_mu_g {
                Some(p) => format!(
                    " (v²/R {:.3}; first principles, with the ramp's overshoot on the yaw mode, {p:.3})",
                    arc.nominal_mu_g
                ),
                None => format!(" (v²/R {:.3})", arc.nominal_mu_g),
            },
            inset.0,
            inset.1,
            lag.0,
            lag.1
        );
    }
    for l in &v.limits {
        println!(
            "5. {} profile against the limits (grip margin {:.2} m/s²): fast-run straights {:.2} m/s² ({:.2} of it), turns {:.2} m/s² in the search and {:.2} m/s² in fast runs ({:.2}; the margin at {:.0} steps/s); at {} steps/s the motor needs {:.1} of its {:.1} mN·m (the margin's share of it up to {:.0} steps/s)",
            l.name,
            l.margin_m_s2,
            l.fast_accel_m_s2,
            l.fast_accel_m_s2 / l.margin_m_s2,
            l.search_turn_m_s2,
            l.fast_turn_m_s2,
            l.fast_turn_m_s2 / l.margin_m_s2,
            l.turn_speed_at_margin,
            robot.profiles[&l.name].fast_sprint_speed,
            l.accel_torque_mn_m,
            l.sprint_pull_out_mn_m,
            l.top_speed_at_margin
        );
    }
    for (name, r) in &v.ringing {
        println!(
            "6. yaw ringing, {name} profile: one wheel a step behind over 8 steps at {} steps/s turns the body {:.2}° (kinematic {:.2}°), overshooting by {:.2}° (shaped, its halves {} steps apart: {:.2}°); it rings with a half period of {:.1} ms (first principles {:.1} ms), damping ratio {:.3} (first principles {:.3}) (robot file: yaw_half_period_ms {})",
            r.steps_s,
            r.settled_deg,
            -(robot.step_m() / (robot.track_mm / 1000.0)).to_degrees(),
            r.overshoot_deg,
            r.shaped_apart_steps,
            r.shaped_swing_deg,
            r.half_period_ms,
            r.predicted_ms,
            r.damping_ratio,
            r.predicted_damping,
            robot.profiles[name].yaw_half_period_ms
        );
    }
    for (name, c) in &v.corrections {
        println!(
            "7. posture corrections, {name} profile: at {} steps/s, {} on alternate wheels (one every 15 steps) each cost the body {:.2} of the half step the firmware counts as lags ({:.2} as the thesis' skips)",
            c.steps_s, c.corrections, c.lag_share, c.skip_share
        );
    }
    for ((name, r), (_, fine)) in v.ringing.iter().zip(&v.ringing_fine) {
        println!(
            "8. sub-steps, {name} profile: check 6 with the rotors and tyres in {:.3} ms sub-steps gives damping ratio {:.3}, half period {:.1} ms, overshoot {:.2}°; in {:.3} ms ones {:.3}, {:.1} ms, {:.2}°",
            ROTOR_DT * 1e3,
            r.damping_ratio,
            r.half_period_ms,
            r.overshoot_deg,
            ROTOR_DT / 8.0 * 1e3,
            fine.damping_ratio,
            fine.half_period_ms,
            fine.overshoot_deg
        );
    }
    for (name, d) in &v.sprints {
        println!(
            "10. sprint drift, {name} profile: {SPRINT_DRIFT_CELLS} cells each ramping at {} steps/s² from {} toward {} steps/s and back end {:.2} mm a cell behind their steps (at most {SPRINT_DRIFT_MOST_MM}), the tyres sliding {:.1} mm",
            d.accel, d.turn_steps_s, d.sprint_steps_s, d.behind_mm_per_cell, d.slid_mm
        );
    }
    for f in failures {
        println!("FAILED: {f}");
    }
    if failures.is_empty() {
        println!("result: ok");
    }
}
