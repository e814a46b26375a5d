//! The physics against first principles (`mousetwin validate`'s checks):
//! kinematic turn radius, the friction limit laterally and longitudinally,
//! and lost steps, on the default robot.

use mousetwin::robot::Robot;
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
fn sliding_on_a_circle_begins_near_mu_g() {
    let s = physics_checks::lateral_slip(&robot());
    assert!(
        (s.onset_mu_g - 1.0).abs() <= 0.1,
        "onset at {:.3} μ·g",
        s.onset_mu_g
    );
    // It cannot exceed what the wheels' share of the weight allows.
    assert!(s.onset_mu_g <= s.predicted_mu_g + 0.01);
}

#[test]
fn a_launch_below_the_grip_holds_and_one_above_spins_the_wheels() {
    let r = robot();
    let gentle = physics_checks::launch(&r, 0.5);
    assert!(!gentle.slipped, "{gentle:?}");
    assert!((gentle.body_mu_g - 0.5).abs() < 0.05, "{gentle:?}");
    let hard = physics_checks::launch(&r, 1.3);
    assert!(hard.slipped, "{hard:?}");
    // The body gets what the tyres can give, not what was commanded.
    assert!(hard.body_mu_g < r.wheel_load_share, "{hard:?}");
}

#[test]
fn steps_are_lost_beyond_the_motor_and_never_on_the_firmware_tables() {
    let r = robot();
    let over = physics_checks::overdrive(&r, 20_000.0, 3000.0);
    assert!(over.lost_steps > 0, "{over:?}");
    assert_eq!(over.lost_steps % 4, 0, "whole electrical cycles");
    for ramp in physics_checks::firmware_ramps(&r) {
        assert_eq!(ramp.lost_steps, 0, "{}", ramp.name);
    }
}

#[test]
fn the_turn_calibration_in_the_robot_file_is_what_the_twin_measures() {
    let r = robot();
    let arc = physics_checks::arc_offset(&r);
    assert!(
        (arc.outside_mm - r.firmware.turn_inset_mm).abs() < 0.5,
        "{arc:?}"
    );
    assert!(
        (arc.behind_mm - r.firmware.turn_lag_mm).abs() < 0.5,
        "{arc:?}"
    );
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
    // stay the config scenes/robots/thesis-stepper.ron gives (default scene).
    assert_eq!(
        mousetwin::firmware_config(&scene::builtin()),
        firmware_core::mock::THESIS
    );
}
