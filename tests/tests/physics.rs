//! The physics against first principles (`mousetwin validate`'s checks):
//! kinematic turn radius, the friction limit laterally and longitudinally,
//! and lost steps, on the default robot.

use mousetwin::robot::{FirmwareParams, Robot};
use mousetwin::scene;
use mousetwin::study::physics_checks;

fn robot() -> Robot {
    scene::builtin().robot
}

#[test]
fn steady_circles_follow_the_kinematic_radius_below_half_the_grip() {
    let r = robot();
    let wheels: Vec<_> = physics_checks::TABLE_4_4
        .iter()
        .map(|&(w, _)| w)
        .chain(physics_checks::CIRCLES)
        .collect();
    let mut gentle = 0;
    for w in wheels {
        let c = physics_checks::circle(&r, w);
        // R = (b/2)(vR + vL)/(vR − vL), checked by hand for one pair.
        if w == (0.05, 0.10) {
            assert!((c.kinematic_m - 0.036 * 3.0).abs() < 1e-12);
        }
        if c.lateral_mu_g < 0.5 {
            gentle += 1;
            assert!(
                c.error.abs() <= 0.02,
                "wheels {w:?}: {:.4} m against {:.4} m",
                c.twin_m,
                c.kinematic_m
            );
        }
    }
    // Table 4.4's three pairs and the faster ones are all below 0.5 μ·g
    // except the tight fast circle.
    assert!(gentle >= 7, "{gentle}");
}

#[test]
fn sliding_on_a_circle_begins_where_the_turn_unloads_the_inner_wheel() {
    let r = robot();
    let s = physics_checks::lateral_slip(&r);
    // The rigid-body formula, written out here: 2 mm ahead of the axle,
    // the front skid 45 mm ahead: 43/45 of the weight on the wheels; the
    // inner one loses m·a·h/b.
    let share = 1.0 - r.com_ahead_mm / r.skids_mm[0].0;
    let formula = share / (1.0 + 2.0 * r.tyre_mu * r.com_height_mm / r.track_mm);
    assert!((s.predicted_mu_g - formula).abs() < 1e-12);
    assert!(
        (s.onset_mu_g - formula).abs() <= 0.05,
        "onset at {:.3} μ·g, rigid body {formula:.3}",
        s.onset_mu_g
    );
    // Without weight transfer both wheels would hold to the wheels' share
    // of the weight (0.956 μ·g): the turn must slide well before.
    assert!(
        s.onset_mu_g < share - 0.15,
        "onset at {:.3} μ·g",
        s.onset_mu_g
    );
}

#[test]
fn a_launch_below_the_grip_holds_and_one_above_spins_the_wheels() {
    let r = robot();
    let gentle = physics_checks::launch(&r, 0.5);
    assert!(!gentle.slipped, "{gentle:?}");
    assert!((gentle.mean_mu_g - 0.5).abs() < 0.05, "{gentle:?}");
    let hard = physics_checks::launch(&r, 1.3);
    assert!(hard.slipped, "{hard:?}");
    // The body gets what the tyres can give, not what was commanded: the
    // back skid takes m·(a·h − g·x_c)/|x_b| off the wheels and drags.
    let (mu, k) = (r.tyre_mu, (r.tyre_mu + r.skid_mu) / r.skids_mm[1].0.abs());
    let limit = (mu + k * r.com_ahead_mm) / (1.0 + k * r.com_height_mm) / mu;
    assert!((hard.limit_mu_g - limit).abs() < 1e-12);
    assert!(
        (hard.body_mu_g - limit).abs() <= 0.05,
        "{hard:?}, limit {limit:.3}"
    );
    // Without weight transfer the tyres would give 0.95 μ·g.
    assert!(hard.body_mu_g < 0.85, "{hard:?}");
}

#[test]
fn steps_are_lost_beyond_the_motor_and_never_on_the_firmware_tables() {
    let r = robot();
    let over = physics_checks::overdrive(&r, 20_000.0, 3000.0);
    assert!(over.lost_steps > 0, "{over:?}");
    assert_eq!(over.lost_steps % 4, 0, "whole electrical cycles");
    for (name, profile) in &r.profiles {
        for ramp in physics_checks::firmware_ramps(&r, name, profile) {
            assert_eq!(ramp.lost_steps, 0, "{}", ramp.name);
        }
    }
}

#[test]
fn the_turn_calibration_in_the_robot_file_is_what_the_twin_measures() {
    let r = robot();
    use physics_checks::TurnOf;
    for (name, p) in &r.profiles {
        for (turn, inset, lag) in [
            (TurnOf::Search, p.turn_inset_mm, p.turn_lag_mm),
            (TurnOf::FastRun, p.fast_turn_inset_mm, p.fast_turn_lag_mm),
        ] {
            // A turn the file leaves uncalibrated says so by zeros (the
            // fast profile's clothoids: calibrated, they did worse).
            if (inset, lag) == (0.0, 0.0) {
                continue;
            }
            let arc = physics_checks::arc_offset(&r, p, turn);
            assert!((arc.outside_mm - inset).abs() < 0.5, "{name}: {arc:?}");
            assert!((arc.behind_mm - lag).abs() < 0.5, "{name}: {arc:?}");
        }
    }
}

#[test]
fn a_clothoid_turn_neither_slides_its_tyres_nor_rings_the_body_as_the_thesis_turn_does() {
    // The fast profile's search turn at 200 steps/s, both ways. The
    // thesis' turn slows the inner wheel within a few steps and the centre
    // with it, so the inner tyre slides and the yaw mode is struck; the
    // clothoid parts the wheels at constant acceleration over one yaw
    // period.
    let r = robot();
    use physics_checks::TurnOf;
    let turns = |clothoid| FirmwareParams {
        search_clothoid_turns: clothoid,
        ..r.profiles["fast"].clone()
    };
    let clothoid = physics_checks::arc_offset(&r, &turns(true), TurnOf::Search);
    let thesis = physics_checks::arc_offset(&r, &turns(false), TurnOf::Search);
    assert!(clothoid.slid_mm < 0.1, "{clothoid:?}");
    assert!(thesis.slid_mm > 1.0, "{thesis:?}");
    assert!(
        clothoid.swing_deg < thesis.swing_deg / 2.0,
        "{clothoid:?} {thesis:?}"
    );
}

#[test]
fn the_yaw_half_period_the_firmware_shapes_corrections_by_is_what_the_twin_rings_at() {
    let r = robot();
    for (name, p) in &r.profiles {
        let ring = physics_checks::yaw_ringing(&r, p);
        let off = p.yaw_half_period_ms / ring.half_period_ms - 1.0;
        assert!(
            off.abs() < 0.05,
            "{name}: {} ms against {ring:?}",
            p.yaw_half_period_ms
        );
        // Lightly damped, by the tyres as first principles say (the
        // explicit rotor step of session 12 gave 0.066 against 0.158): an
        // unshaped correction swings the body past its new heading by
        // most of the step; the shaped one hardly at all.
        assert!(
            (ring.damping_ratio / ring.predicted_damping - 1.0).abs() < 0.15,
            "{name}: {ring:?}"
        );
        assert!(ring.overshoot_deg > 0.4, "{name}: {ring:?}");
        assert!(ring.shaped_swing_deg < 0.1, "{name}: {ring:?}");
    }
}

#[test]
fn the_yaw_mode_rings_the_same_with_rotor_sub_steps_eight_times_finer() {
    // The rotor is 50 times lighter at the rim than the body, and the
    // motor's and the tyre's damping act on it within a sub-step: stepped
    // explicitly, the yaw mode's damping ratio was 0.066 in 0.1 ms
    // sub-steps and 0.14 in 0.025 ms ones. Solved implicitly, the twin's
    // sub-step gives what a finer one gives.
    let r = robot();
    let p = &r.profiles["fast"];
    let coarse = physics_checks::yaw_ringing(&r, p);
    let fine = physics_checks::yaw_ringing_at(&r, p, mousetwin::physics::mouse::ROTOR_DT / 8.0);
    assert!(
        (coarse.damping_ratio / fine.damping_ratio - 1.0).abs() < 0.05,
        "{coarse:?} against {fine:?}"
    );
    assert!(
        (coarse.half_period_ms / fine.half_period_ms - 1.0).abs() < 0.01,
        "{coarse:?} against {fine:?}"
    );
    assert!(
        (coarse.overshoot_deg - fine.overshoot_deg).abs() < 0.03,
        "{coarse:?} against {fine:?}"
    );
}

#[test]
fn a_search_correction_costs_the_body_the_half_step_the_firmware_counts() {
    // Every posture correction shortens the centre's travel by half a
    // step in the firmware's count. Made as a lag it does so in the twin;
    // the thesis' skipped pulse jolts the rotor and costs the body a
    // quarter less (0.76) at the thesis' 200 steps/s, so the search drifts
    // ahead of its count where no post puts it right (docs/faults.md); at
    // the fast profile's 400 steps/s the jolt costs it 0.94.
    let r = robot();
    for (name, p) in &r.profiles {
        let c = physics_checks::correction_cost(&r, p);
        assert!(c.corrections > 150, "{name}: {c:?}");
        assert!((c.lag_share - 1.0).abs() < 0.05, "{name}: {c:?}");
        if name == "thesis" {
            assert!(c.skip_share < 0.8, "{name}: {c:?}");
        }
    }
}

#[test]
fn a_sprinting_search_keeps_its_count_where_the_grip_margin_would_not() {
    // Each cell of `race`'s search ramps from its turn speed toward its
    // sprint and back. At the grip margin's 4370 steps/s² the tyres slide
    // more while it accelerates than while it brakes, and the mouse falls
    // behind its steps by more than a millimetre a cell: eleven cells of a
    // corridor without posts put it past a post fix's 15 mm
    // (docs/physics.md, "A sprint's ramps slide the tyres"). At the
    // profile's own acceleration it keeps its count.
    let r = robot();
    let race = &r.profiles["race"];
    let own = physics_checks::sprint_drift(&r, race).expect("race sprints");
    assert!(
        own.behind_mm_per_cell.abs() < physics_checks::SPRINT_DRIFT_MOST_MM,
        "{own:?}"
    );
    let at_margin = FirmwareParams {
        search_accel: 4370,
        ..race.clone()
    };
    let fast = physics_checks::sprint_drift(&r, &at_margin).expect("sprints");
    assert!(fast.behind_mm_per_cell > 1.0, "{fast:?}");
    // A search that cruises is not driven so.
    assert!(physics_checks::sprint_drift(&r, &r.profiles["sprint-search"]).is_none());
}

#[test]
fn the_whole_validation_passes_on_the_default_robot() {
    let r = robot();
    let v = physics_checks::validate(&r);
    assert_eq!(v.failures(), Vec::<String>::new());
}

#[test]
fn the_firmware_tests_mock_config_is_what_the_shipped_robot_file_flashes() {
    // firmware-core's unit tests and example run on mock::THESIS; it must
    // stay the config scenes/robots/thesis-stepper.ron's thesis profile
    // gives (the default scene with that profile).
    let mut thesis = scene::builtin();
    thesis.scene.profile = "thesis".into();
    assert_eq!(
        mousetwin::firmware_config(&thesis),
        firmware_core::mock::THESIS
    );
}

#[test]
fn validate_states_each_profiles_use_of_the_grip_margin_and_the_motor() {
    let r = robot();
    let p = &r.profiles["thesis"];
    let l = physics_checks::profile_limits(&r, "thesis", p);
    let step = 1.8f64.to_radians() * 0.025;
    let margin = 0.5 * 0.7 * 9.80665;
    assert!((l.margin_m_s2 - margin).abs() < 1e-9);
    let a = 4000.0 * step;
    assert!((l.fast_accel_m_s2 - a).abs() < 1e-9);
    // Half the mass's force at a 25 mm wheel, and the rotor's 5e-6 kg·m².
    let torque = 0.4 * a / 2.0 * 0.025 + 5e-6 * a / 0.025;
    assert!((l.accel_torque_mn_m - torque * 1000.0).abs() < 1e-6);
    // The curve's 75 mN·m at 1000 steps/s, and its share at the margin:
    // 2 × 16.3 mN·m is met up to 2080 steps/s (35 at 2000, 22 at 2500).
    assert!((l.sprint_pull_out_mn_m - 75.0).abs() < 1e-9);
    let at = 2000.0 + (35.0 - 2.0 * torque * 1000.0) / (13.0 / 500.0);
    assert!(
        (l.top_speed_at_margin - at).abs() <= 10.0,
        "{l:?} against {at}"
    );
    // A 65 mm arc (25 mm straights) with the outer wheel 36 mm further out:
    // v²/R = margin at the centre.
    let outer = (margin * 0.065).sqrt() * 0.101 / 0.065 / step;
    assert!((l.turn_speed_at_margin - outer).abs() < 1e-6);
    let centre = 200.0 * step * 0.065 / 0.101;
    assert!((l.fast_turn_m_s2 - centre * centre / 0.065).abs() < 1e-9);
}

#[test]
fn a_ramp_on_an_undamped_yaw_mode_overshoots_as_the_closed_form_says() {
    // Undamped, a ramp of length T leaves the rate swinging about its
    // final value by |sin(ωT/2)| / (ωT/2); the judge's mean of ten 1 ms
    // samples keeps about sin(ω·4.5 ms)/(ω·4.5 ms) of it. None for T one
    // period.
    let half = 0.0462;
    let w = std::f64::consts::PI / half;
    let window = (w * 0.0045).sin() / (w * 0.0045);
    for periods in [1.0, 1.5, 2.0, 2.5] {
        let ramp = 2.0 * half * periods;
        let x = w * ramp / 2.0;
        let closed = 1.0 + (x.sin() / x).abs() * window;
        let model = physics_checks::ramp_overshoot(0.0, half, ramp);
        assert!(
            (model - closed).abs() < 0.003,
            "{periods} periods: {model} against {closed}"
        );
    }
    // Damped, no ramp of one period cancels the swing it starts.
    assert!(physics_checks::ramp_overshoot(0.158, half, 2.0 * half) > 1.05);
}

#[test]
fn a_clothoid_peaks_where_v2_over_r_and_its_ramps_overshoot_on_the_yaw_mode_put_it() {
    // The search's clothoid of `sprint-search` (50 mm) at its own speed and
    // faster, and the fast runs' (65 mm): the twin's peak is within 3 % of
    // first principles', and 6 % or more above v²/R (the ramp over one
    // yaw period does not cancel a damped mode's swing).
    let r = robot();
    use physics_checks::TurnOf;
    let p = &r.profiles["sprint-search"];
    for (speed, turn) in [
        (p.search_turn_speed, TurnOf::Search),
        (500, TurnOf::Search),
        (p.fast_turn_speed, TurnOf::FastRun),
    ] {
        let profile = FirmwareParams {
            search_turn_speed: speed,
            ..p.clone()
        };
        let a = physics_checks::arc_offset(&r, &profile, turn);
        let predicted = a.predicted_mu_g.expect("a clothoid");
        assert!(
            (a.peak_lateral_mu_g / predicted - 1.0).abs() < 0.03,
            "{speed}: {a:?}"
        );
        assert!(
            a.peak_lateral_mu_g > 1.06 * a.nominal_mu_g,
            "{speed}: {a:?}"
        );
    }
}
