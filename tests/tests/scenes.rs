//! Scene and robot files: the shipped ones load, bad ones get errors that
//! name the file, the line and what was expected.

use std::path::Path;

use mousetwin::robot::Robot;
use mousetwin::scene::{self, Scene};

#[test]
fn the_default_scene_on_disk_is_the_built_in_one() {
    let disk = scene::load(&mousetwin_tests::repo_root().join("scenes/default.ron")).unwrap();
    let builtin = scene::builtin();
    assert_eq!(disk.scene, builtin.scene);
    assert_eq!(disk.robot, builtin.robot);
    assert_eq!(disk.maze.maze, builtin.maze.maze);
    assert_eq!(disk.strategy, builtin.strategy);
}

#[test]
fn every_shipped_robot_and_scene_loads() {
    let root = mousetwin_tests::repo_root().join("scenes");
    let mut n = 0;
    for entry in std::fs::read_dir(&root).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    for entry in std::fs::read_dir(root.join("robots")).unwrap() {
        let path = entry.unwrap().path();
        Robot::read(&path).unwrap_or_else(|e| panic!("{e}"));
        n += 1;
    }
    assert!(n >= 2);
}

const SCENE: &str = include_str!("../../scenes/default.ron");
const ROBOT: &str = include_str!("../../scenes/robots/thesis-stepper.ron");

#[test]
fn a_syntax_error_names_file_line_and_column() {
    let text = SCENE.replace("seed: 2013,", "seed: 2013");
    let e = Scene::parse(Path::new("s.ron"), &text)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("s.ron:"), "{e}");
    let line: usize = e.split(':').nth(1).unwrap().parse().unwrap();
    let want = text
        .lines()
        .position(|l| l.contains("time_limit_s:"))
        .unwrap()
        + 1;
    assert_eq!(line, want, "{e}");
}

#[test]
fn a_missing_field_is_named() {
    let text: String = SCENE
        .lines()
        .filter(|l| !l.trim_start().starts_with("fast_runs"))
        .collect::<Vec<_>>()
        .join("\n");
    let e = Scene::parse(Path::new("s.ron"), &text)
        .unwrap_err()
        .to_string();
    assert!(e.contains("fast_runs"), "{e}");
}

#[test]
fn an_unknown_algorithm_lists_the_known_ones_at_its_line() {
    let text = SCENE.replace("\"optimal\"", "\"astar\"");
    let e = Scene::parse(Path::new("s.ron"), &text)
        .unwrap_err()
        .to_string();
    let want = text.lines().position(|l| l.contains("algorithm:")).unwrap() + 1;
    assert!(
        e.starts_with(&format!("s.ron:{want}: field `algorithm`")),
        "{e}"
    );
    assert!(e.contains("flood-frl"), "{e}");
}

#[test]
fn an_impossible_robot_value_is_named_with_what_was_expected() {
    for (from, to, field) in [
        ("mass_kg: 0.40", "mass_kg: -1.0", "mass_kg"),
        ("tyre_mu: 0.7", "tyre_mu: 0.0", "tyre_mu"),
        ("fast_accel: 4000", "fast_accel: 12000", "profiles"),
        (
            "com_height_mm: 22.0",
            "com_height_mm: -3.0",
            "com_height_mm",
        ),
        (
            "fast_turn_inset_mm: -0.8",
            "fast_turn_inset_mm: 40.0",
            "fast_turn_inset_mm",
        ),
        (
            "fast_stair_turn_speed: 480",
            "fast_stair_turn_speed: 600",
            "fast_stair_turn_speed",
        ),
        (
            "fast_sprint_speed: 1400",
            "fast_sprint_speed: 900",
            "fast_sprint_speed",
        ),
        ("dropout_guard: 0.05", "dropout_guard: 1.5", "dropout_guard"),
        (
            "fast_turn_straight_mm: 25.0",
            "fast_turn_straight_mm: 45.0",
            "fast_turn_straight_mm",
        ),
        (
            "guarded_sprint_speed: 1400",
            "guarded_sprint_speed: 900",
            "guarded_sprint_speed",
        ),
        (
            "search_sprint_speed: 1000",
            "search_sprint_speed: 300",
            "search_sprint_speed",
        ),
        (
            "search_stair_turn_speed: 420",
            "search_stair_turn_speed: 600",
            "search_stair_turn_speed",
        ),
        (
            "search_stair_turn_straight_mm: 40.0",
            "search_stair_turn_straight_mm: 45.0",
            "search_stair_turn_straight_mm",
        ),
        (
            "skids_mm: [(45.0, 0.0), (-40.0, 0.0)]",
            "skids_mm: [(-40.0, 0.0)]",
            "skids_mm",
        ),
    ] {
        assert!(ROBOT.contains(from), "{from}");
        let text = ROBOT.replace(from, to);
        let e = Robot::parse(Path::new("r.ron"), &text)
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("field `{field}`: expected")), "{e}");
    }
}

#[test]
fn a_missing_maze_file_is_reported_with_its_path() {
    let dir = std::env::temp_dir().join(format!("mousetwin-scene-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    std::fs::write(dir.join("robots/thesis-stepper.ron"), ROBOT).unwrap();
    std::fs::write(dir.join("s.ron"), SCENE).unwrap();
    let e = scene::load(&dir.join("s.ron")).unwrap_err().to_string();
    assert!(e.contains("twin-2013.txt"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_profile_the_robot_does_not_have_is_named_with_its_line_and_the_profiles() {
    let dir = std::env::temp_dir().join(format!("mousetwin-profile-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    std::fs::create_dir_all(dir.join("mazes")).unwrap();
    std::fs::write(dir.join("robots/thesis-stepper.ron"), ROBOT).unwrap();
    std::fs::write(
        dir.join("mazes/twin-2013.txt"),
        include_str!("../../scenes/mazes/twin-2013.txt"),
    )
    .unwrap();
    let text = SCENE.replace("profile: \"race\",", "profile: \"warp\",");
    assert!(text.contains("warp"));
    std::fs::write(dir.join("s.ron"), &text).unwrap();
    let e = scene::load(&dir.join("s.ron")).unwrap_err().to_string();
    let line = text.lines().position(|l| l.contains("warp")).unwrap() + 1;
    assert!(e.contains(&format!("s.ron:{line}: field `profile`")), "{e}");
    assert!(e.contains("thesis"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

const FAULTY: &str = include_str!("../../scenes/faulty-board.ron");

/// The error a scene's fault options give, checked against the default robot.
fn fault_error(text: &str) -> String {
    let robot = scene::builtin().robot;
    match Scene::parse(Path::new("f.ron"), text) {
        Err(e) => e.to_string(),
        Ok((s, _)) => s
            .faults
            .check(Path::new("f.ron"), text, &robot)
            .unwrap_err()
            .to_string(),
    }
}

#[test]
fn bad_fault_options_are_named_with_their_line_and_what_was_expected() {
    let line_of = |text: &str, what: &str| text.lines().position(|l| l.contains(what)).unwrap() + 1;

    let text = FAULTY.replace("stuck: [],", "stuck: [(sensor: \"U9\", on: true)],");
    let e = fault_error(&text);
    let want = format!("f.ron:{}: field `sensor`", line_of(&text, "sensor: \"U9\""));
    assert!(e.starts_with(&want), "{e}");
    assert!(e.contains("U1, U2, U3, U4, U5"), "{e}");

    let text = FAULTY.replace("ir_dropout: 0.02", "ir_dropout: 1.5");
    let e = fault_error(&text);
    let want = format!(
        "f.ron:{}: field `ir_dropout`",
        line_of(&text, "ir_dropout:")
    );
    assert!(e.starts_with(&want), "{e}");
    assert!(e.contains("from 0 to 1"), "{e}");

    let text = FAULTY.replace("motor: \"left\"", "motor: \"middle\"");
    assert!(fault_error(&text).contains("\"left\", \"right\" or \"both\""));

    let text = FAULTY.replace("ir_dropout:", "ir_dropouts:");
    let e = fault_error(&text);
    assert!(e.contains("ir_dropouts"), "{e}");
    assert!(
        e.starts_with(&format!("f.ron:{}:", line_of(&text, "ir_dropouts"))),
        "{e}"
    );
}

#[test]
fn a_profile_is_its_bases_fields_with_its_own_written_over_them() {
    let robot = Robot::parse(Path::new("r.ron"), ROBOT).unwrap();
    let [fast, sprint, search] =
        ["fast", "sprint", "sprint-search"].map(|name| robot.profiles[name].clone());
    // What `sprint` writes, over `fast`; what `sprint-search` writes, over
    // `sprint`; everything else is its base's.
    assert_eq!(sprint.fast_sprint_speed, 1950);
    assert_eq!(fast.fast_sprint_speed, 1400);
    assert_eq!(search.fast_sprint_speed, 1950);
    assert_eq!(search.search_speed, 650);
    assert_eq!(sprint.search_speed, fast.search_speed);
    assert_eq!(search.fast_top_speed, fast.fast_top_speed);
    // A field changed in the base changes in the profiles built on it
    // (fast's pivot speed: the thesis writes its own).
    let at = ROBOT.match_indices("pivot_speed: 300").nth(1).unwrap().0;
    let text = format!("{}pivot_speed: 310{}", &ROBOT[..at], &ROBOT[at + 16..]);
    let robot = Robot::parse(Path::new("r.ron"), &text).unwrap();
    for name in ["fast", "sprint", "sprint-search"] {
        assert_eq!(robot.profiles[name].pivot_speed, 310, "{name}");
    }
    assert_eq!(robot.profiles["thesis"].pivot_speed, 300);
}

#[test]
fn a_bad_base_is_named_with_its_profiles_line_and_what_was_expected() {
    let line_of = |text: &str, key: &str| text.lines().position(|l| l.contains(key)).unwrap() + 1;
    let error = |text: &str| {
        Robot::parse(Path::new("r.ron"), text)
            .unwrap_err()
            .to_string()
    };
    // A base that is not a profile: the profiles that are.
    let text = ROBOT.replace("base: \"fast\"", "base: \"fats\"");
    let e = error(&text);
    let line = line_of(&text, "\"sprint\": (");
    assert!(e.starts_with(&format!("r.ron:{line}:")), "{e}");
    assert!(e.contains("base `fats` is not a profile"), "{e}");
    assert!(
        e.contains("fast, race, sprint, sprint-search, thesis"),
        "{e}"
    );
    // Bases that lead back: `fast` built on `sprint-search`.
    let text = ROBOT.replace(
        "\"fast\": (",
        "\"fast\": (\n            base: \"sprint-search\",",
    );
    let e = error(&text);
    assert!(e.contains("lead back"), "{e}");
    // A field its base does not have, and a value of the wrong type.
    for (from, to, what) in [
        ("search_speed: 650", "search_speeed: 650", "search_speeed"),
        (
            "search_speed: 650",
            "search_speed: \"fast\"",
            "Expected integer",
        ),
    ] {
        let text = ROBOT.replace(from, to);
        let e = error(&text);
        let line = line_of(&text, "\"sprint-search\": (");
        assert!(e.starts_with(&format!("r.ron:{line}:")), "{e}");
        assert!(
            e.contains("profile `sprint-search`") && e.contains(what),
            "{e}"
        );
    }
}
