//! `mousetwin mms` with real mouse programs: the mice in `tests/mice/`
//! (a Python wall follower, a flood-fill mouse in C that the test
//! compiles, a scripted Python mouse for the protocol and for bad
//! behaviour) and the firmware's own brain (`mousetwin mms-mouse`).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{mousetwin, shared, stderr, stdout};
use firmware_core::Strategy;
use mousetwin::grid;
use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_mousetwin");

fn mice() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/mice")
}

fn mouse(name: &str) -> String {
    mice().join(name).display().to_string()
}

/// A fresh directory for one test's files.
fn temp(name: &str) -> tempfile::TempDir {
    common::temp("mms", name)
}

/// The flood-fill mouse, compiled from C by the system's C compiler.
fn flood_fill_mouse() -> String {
    static BUILT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            // Kept for the whole test run: every test that needs it shares it.
            let out = temp("cc").keep().join("floodfill");
            let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
            let status = Command::new(cc)
                .args(["-O2", "-Wall", "-Werror", "-o"])
                .arg(&out)
                .arg(mice().join("floodfill.c"))
                .status()
                .expect("a C compiler (cc) is on the PATH");
            assert!(status.success(), "floodfill.c does not compile");
            out.display().to_string()
        })
        .clone()
}

/// The JSON lines of a run.
fn lines(o: &Output) -> Vec<Value> {
    stdout(o)
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect()
}

/// `mousetwin mms ARGS -- MOUSE...`: its single JSON line.
fn host(args: &[&str], mouse: &[&str]) -> (Output, Value) {
    let mut all: Vec<&str> = vec!["mms"];
    all.extend(args);
    all.push("--");
    all.extend(mouse);
    let o = mousetwin(&all);
    let mut l = lines(&o);
    assert_eq!(l.len(), 1, "{}", stderr(&o));
    (o, l.remove(0))
}

fn stat(report: &Value, name: &str) -> f64 {
    report["stats"][name].as_f64().expect(name)
}

/// Every `n`th maze of a shared set, in name order.
fn every(set: &str, n: usize) -> Option<Vec<PathBuf>> {
    let dir = shared(set)?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("lists")
        .map(|e| e.expect("entry").path())
        .collect();
    files.sort();
    Some(files.into_iter().step_by(n).collect())
}

/// Whether mms's goal (the centre) can be reached from (0, 0) in the
/// maze file: its goal is the centre, and a path leads there.
fn mms_solvable(path: &Path) -> bool {
    let file = mousetwin::mazefile::read(path).unwrap();
    let centre = (file.maze.width() / 2, file.maze.height() / 2);
    let in_centre = |c: firmware_core::Cell| {
        [centre.0 - 1, centre.0].contains(&(c.x as usize))
            && [centre.1 - 1, centre.1].contains(&(c.y as usize))
    };
    file.start == firmware_core::Cell::new(0, 0)
        && file.goals.len() == 4
        && file.goals.iter().all(in_centre)
        && grid::true_shortest(&file).is_some()
}

fn paths(files: &[PathBuf]) -> Vec<&str> {
    files.iter().map(|p| p.to_str().expect("utf-8")).collect()
}

#[test]
fn the_brain_as_an_mms_mouse_walks_the_cells_and_turns_of_solve() {
    let mut mazes =
        vec![PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/mazes/twin-2013.txt")];
    if let Some(more) = every("classic", 60) {
        mazes.extend(more);
    }
    let mut args = paths(&mazes);
    args.extend(["--jobs", "2"]);
    let mut all = vec!["mms"];
    all.extend(&args);
    all.extend(["--", BIN, "mms-mouse", "--algorithm", "optimal"]);
    let o = mousetwin(&all);
    let reports = lines(&o);
    assert_eq!(reports.len(), mazes.len());
    let mut compared = 0;
    for r in &reports {
        let file = mousetwin::mazefile::read(Path::new(r["maze"].as_str().unwrap())).unwrap();
        let solve = grid::run(&file, Strategy::Optimal, &grid::Settings::builtin()).unwrap();
        // mms's centre and start are the file's on these mazes.
        let centre = file.goals.len() == 4 && file.start == firmware_core::Cell::new(0, 0);
        if !centre || file.start_heading() != firmware_core::Dir::North {
            continue;
        }
        compared += 1;
        let fast = solve.timed.as_ref().map_or((0, 0), |t| (t.cells, t.turns));
        assert_eq!(
            r["cells"].as_f64().unwrap(),
            (solve.search_cells + fast.0) as f64,
            "{}",
            r["maze"]
        );
        assert_eq!(
            r["turns"].as_u64().unwrap(),
            (solve.search_turns + fast.1) as u64,
            "{}",
            r["maze"]
        );
        // mms counts distance in half-steps.
        assert_eq!(
            stat(r, "total-distance"),
            2.0 * r["cells"].as_f64().unwrap()
        );
        assert_eq!(r["solved"], solve.cells_to_goal.is_some(), "{}", r["maze"]);
        assert!(
            r["marked"]["walls"].as_u64().unwrap() > 0,
            "it shows its walls"
        );
        assert!(
            r["marked"]["texts"].as_u64().unwrap() > 0,
            "and its step map"
        );
    }
    assert!(compared >= 1, "no maze to compare on");
}

#[test]
fn a_compiled_flood_fill_mouse_gets_the_statistics_of_mms_rules() {
    let Some(mazes) = every("classic", 20) else {
        return;
    };
    let mazes: Vec<PathBuf> = mazes.into_iter().filter(|m| mms_solvable(m)).collect();
    let ff = flood_fill_mouse();
    let mut all = vec!["mms"];
    all.extend(paths(&mazes));
    all.extend(["--jobs", "2", "--", &ff]);
    let o = mousetwin(&all);
    let reports = lines(&o);
    assert_eq!(reports.len(), mazes.len(), "{}", stderr(&o));
    for r in &reports {
        assert_eq!(r["solved"], true, "{}", r["maze"]);
        // The mouse's own tally of mms's rules, its getStat answers and
        // the host's report agree on every statistic.
        let log: Vec<&str> = r["log"]["tail"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l.as_str().unwrap())
            .collect();
        for name in [
            "total-distance",
            "total-effective-distance",
            "total-turns",
            "best-run-distance",
            "best-run-effective-distance",
            "best-run-turns",
            "score",
        ] {
            let value = |kind: &str| -> f64 {
                let prefix = format!("{kind} {name} ");
                log.iter()
                    .find_map(|l| l.strip_prefix(&prefix))
                    .unwrap_or_else(|| panic!("{}: no '{prefix}' in {log:?}", r["maze"]))
                    .parse()
                    .unwrap()
            };
            let tally = value("tally");
            assert!(
                (value("stat") - tally).abs() < 1e-3 && (stat(r, name) - tally).abs() < 1e-3,
                "{}: {name}: tally {tally}, getStat {}, report {}",
                r["maze"],
                value("stat"),
                stat(r, name)
            );
        }
        // Three trips: out, home, out again with whole straights.
        assert_eq!(r["runs_finished"], 2, "{}", r["maze"]);
        assert!(stat(r, "best-run-effective-distance") < stat(r, "best-run-distance"));
        assert_eq!(r["ending"], "the mouse exited (closed its output)");
    }
}

#[test]
fn a_python_wall_follower_solves_what_the_left_hand_rule_can_and_fails_the_rest() {
    let Some(training) = shared("training") else {
        return;
    };
    let easy = training.join("practice-8x8-a.txt");
    let (o, r) = host(
        &[easy.to_str().unwrap()],
        &["python3", &mouse("wall_follower.py")],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(r["solved"], true);
    assert_eq!(r["runs_finished"], 1);
    assert_eq!(
        stat(&r, "total-distance"),
        2.0 * r["cells"].as_f64().unwrap()
    );
    assert!(r["marked"]["colors"].as_u64().unwrap() > 0);
    // A competition maze beats a wall follower: not solved, and the exit
    // status says so.
    let Some(classic) = shared("classic") else {
        return;
    };
    let hard = classic.join("japan2013ef.txt");
    let (o, r) = host(
        &[hard.to_str().unwrap()],
        &["python3", &mouse("wall_follower.py")],
    );
    assert!(!o.status.success());
    assert_eq!(r["solved"], false);
    assert_eq!(stat(&r, "score"), 2000.0);
    assert_eq!(r["program"], "exited with status 1");
}

/// Runs the scripted mouse with `script` on `maze` (default: the
/// default maze) and `behaviour`: the report and the replies it read.
fn scripted(script: &str, behaviour: &str, args: &[&str]) -> (Value, Vec<String>) {
    let tmp = temp(&format!("script-{behaviour}"));
    let dir = tmp.path();
    let replies = dir.join("replies.txt");
    let mut all = vec!["mms"];
    all.extend(args);
    all.extend(["--timeout", "3", "--"]);
    let py = mouse("scripted.py");
    all.extend(["python3", &py, replies.to_str().unwrap(), behaviour]);
    let o = Command::new(BIN)
        .args(&all)
        .env("MOUSE_SCRIPT", script)
        .output()
        .expect("runs");
    let mut l = lines(&o);
    assert_eq!(l.len(), 1, "{}", stderr(&o));
    let text = std::fs::read_to_string(&replies).unwrap_or_default();
    (l.remove(0), text.lines().map(str::to_string).collect())
}

#[test]
fn every_command_gets_mms_s_reply_on_the_grid() {
    // On the default maze, whose start cell is open to the north only.
    let maze = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/mazes/twin-2013.txt");
    let file = mousetwin::mazefile::read(&maze).unwrap();
    let script = [
        "mazeWidth",
        "mazeHeight",
        "wallLeft",
        "wallRight",
        "wallBack",
        "wallFront",
        "wallFront 3",
        "wallFrontLeft",
        "wallFrontRight",
        "wallBackLeft",
        "wallBackRight",
        "setWall 0 0 w",
        "clearWall 0 0 w",
        "setWall 0 0 e",
        "setColor 0 0 G",
        "setColor 1 1 r",
        "clearColor 1 1",
        "setColor 2 2 y",
        "clearAllColor",
        "setColor 3 3 b",
        "setText 0 0 start here",
        "setText 1 0 x",
        "clearText 1 0",
        "setText 2 0 y",
        "clearAllText",
        "setText 0 1 kept",
        "~dance",
        "moveForward x",
        "wasReset",
        "getStat score",
        "getStat best-run-distance",
        "moveForward",
        "moveForwardHalf",
        "moveForwardHalf",
        "turnRight90",
        "turnLeft",
        "turnRight",
        "turnLeft90",
        "turnLeft45",
        "turnRight45",
        "getStat total-distance",
        "getStat total-effective-distance",
        "getStat total-turns",
        "getStat current-run-distance",
        "ackReset",
        "getStat total-effective-distance",
        "getStat current-run-turns",
        "getStat current-run-effective-distance",
        "getStat best-run-turns",
        "getStat best-run-effective-distance",
    ]
    .join("\n");
    let (r, replies) = scripted(&script, "exit", &[maze.to_str().unwrap()]);
    let wall = |x: u8, y: u8, d| {
        file.maze.side(firmware_core::Cell::new(x, y), d) != firmware_core::Side::Open
    };
    use firmware_core::Dir::*;
    // The half-steps go north from (0, 1)'s centre if its north side is
    // open: then 2 + 1 + 1 half-steps, else the move into (0, 1) only.
    let half = if wall(0, 1, North) { "crash" } else { "ack" };
    let d = if wall(0, 1, North) { "2" } else { "4" };
    let want: Vec<String> = [
        &file.maze.width().to_string(),
        &file.maze.height().to_string(),
        &wall(0, 0, West).to_string(),
        &wall(0, 0, East).to_string(),
        &wall(0, 0, South).to_string(),
        &wall(0, 0, North).to_string(),
        // Two cells on: (0, 1)'s north side, or a wall before it.
        &(wall(0, 0, North) || wall(0, 1, North)).to_string(),
        // Diagonals from a cell's centre look at its corners.
        "true",
        "true",
        "true",
        "true",
        // "dance" gets no reply; "moveForward x" moves 0 cells: crash.
        "crash",
        "false",
        "2000",
        "-1",
        "ack",
        half,
        half,
        "ack",
        "ack",
        "ack",
        "ack",
        "ack",
        "ack",
        // Each move's effective distance is its own (none is over 2).
        d,
        d,
        "6",
        d,
        "ack",
        // The reset's 15 points go on the next run, not yet begun.
        d,
        "6",
        d,
        "-1",
        "-1",
    ]
    .map(str::to_string)
    .to_vec();
    assert_eq!(replies, want, "{r}");
    assert_eq!(r["bad_lines"], 2);
    assert_eq!(r["bad_examples"][0]["text"], "dance");
    assert_eq!(r["bad_examples"][1]["text"], "moveForward x");
    assert_eq!(r["marked"]["colors"], 1);
    assert_eq!(r["marked"]["texts"], 1);
    assert_eq!(r["marked"]["walls"], 1);
    assert_eq!(r["turns"], 6);
    assert_eq!(r["ending"], "the mouse exited (closed its output)");
    assert_eq!(r["program"], "exited with status 0");
}

#[test]
fn every_bad_behaviour_of_a_mouse_ends_its_run_with_that_reason() {
    // How the program ended, where it does not race the host: a flooding
    // mouse may die of its broken pipe before it is killed.
    let cases = [
        (
            "silent",
            "timeout: the mouse sent nothing for 3.0 s",
            Some("still running: killed"),
        ),
        (
            "flood",
            "flood: 100000 lines without a move or a turn",
            None,
        ),
        (
            "long-line",
            "flood: a line over 65536 bytes",
            Some("still running: killed"),
        ),
        (
            "close-out",
            "the mouse exited (closed its output)",
            Some("still running: killed"),
        ),
        (
            "close-in",
            "the mouse closed its input (stopped reading replies)",
            Some("still running: killed"),
        ),
        (
            "segfault",
            "the mouse exited (closed its output)",
            Some("killed by signal 11"),
        ),
    ];
    for (behaviour, ending, program) in cases {
        let (r, replies) = scripted("mazeWidth", behaviour, &[]);
        assert_eq!(replies, ["16"], "{behaviour}");
        assert_eq!(r["ending"], ending, "{behaviour}");
        if let Some(p) = program {
            assert_eq!(r["program"], p, "{behaviour}");
        }
        assert_eq!(r["solved"], false);
    }
    // A mouse that cannot start is an error line, not a hang.
    let o = mousetwin(&["mms", "--", "/nonexistent/mouse"]);
    assert!(!o.status.success());
    let r = &lines(&o)[0];
    assert!(
        r["error"]
            .as_str()
            .unwrap()
            .contains("cannot start the mouse"),
        "{r}"
    );
}

#[test]
fn a_mouse_that_hangs_on_one_maze_loses_no_other_result_of_a_batch() {
    let (Some(training), Some(halfsize)) = (shared("training"), shared("halfsize")) else {
        return;
    };
    let tmp = temp("batch");
    let dir = tmp.path();
    let replies = dir.join("r.txt");
    let wide = training.join("practice-8x8-a.txt");
    // The half-size maze is 32 cells wide: there the mouse hangs.
    let small = halfsize.join("japan2013hes.txt");
    let o = Command::new(BIN)
        .args(["mms", small.to_str().unwrap(), wide.to_str().unwrap()])
        .args(["--jobs", "2", "--timeout", "3", "--", "python3"])
        .arg(mouse("scripted.py"))
        .arg(&replies)
        .env("MOUSE_SCRIPT", "mazeWidth")
        .env("MOUSE_HANG_IF_WIDTH", "32")
        .output()
        .expect("runs");
    let reports = lines(&o);
    assert_eq!(reports.len(), 2);
    let ending = |m: &Path| {
        reports
            .iter()
            .find(|r| r["maze"] == m.to_str().unwrap())
            .map(|r| r["ending"].as_str().unwrap().to_string())
            .unwrap()
    };
    assert!(ending(&small).starts_with("timeout"));
    assert_eq!(ending(&wide), "the mouse exited (closed its output)");
    assert!(stderr(&o).contains("2 mazes: 0 solved"));
}

#[test]
fn in_physics_mode_mice_drive_the_thesis_robot_on_what_its_sensors_read() {
    let Some(training) = shared("training") else {
        return;
    };
    let easy = training.join("practice-8x8-a.txt");
    let easy = easy.to_str().unwrap();
    // The Python wall follower, on the physical robot.
    let (o, r) = host(
        &["--physics", easy],
        &["python3", &mouse("wall_follower.py")],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let p = &r["physics"];
    assert_eq!(
        (r["solved"].clone(), p["clean"].clone()),
        (true.into(), true.into()),
        "{r}"
    );
    assert!(p["runs"][0]["time_s"].as_f64().unwrap() > 0.0);
    // The compiled flood fill: every wall answer the firmware had read
    // is the true maze's.
    let ff = flood_fill_mouse();
    let (o, r) = host(&["--physics", easy], &[&ff]);
    assert!(o.status.success(), "{}", stderr(&o));
    let walls = &r["physics"]["walls"];
    assert!(walls["read"].as_u64().unwrap() > 100, "{walls}");
    assert_eq!(walls["wrong"], 0);
    assert!(stderr(&o).contains("clean"));
    // The brain itself as a mouse, on the default scene.
    let (o, r) = host(&["--physics"], &[BIN, "mms-mouse"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(r["physics"]["clean"], true);
    assert!(r["physics"]["best_score_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn in_physics_mode_half_steps_and_45_degree_turns_are_refused() {
    let script = [
        "moveForwardHalf",
        "turnLeft45",
        "wallFront",
        "turnRight",
        "moveForward",
        "getStat total-distance",
    ]
    .join("\n");
    let (r, replies) = scripted(&script, "exit", &["--physics"]);
    // The default maze's start cell is open to the north only.
    assert_eq!(
        replies,
        ["crash", "crash", "false", "ack", "crash", "0"],
        "{r}"
    );
    assert_eq!(r["crashes"], 3);
    let notes = r["notes"].to_string();
    assert!(
        notes.contains("whole cells") && notes.contains("quarter turns"),
        "{notes}"
    );
    // The robot did not move: nothing touched a wall.
    assert_eq!(r["physics"]["contacts"], 0);
}

#[test]
fn a_touch_reaches_the_mouse_as_was_reset_and_it_starts_over() {
    // The faulty board drops 40 steps 20 s in: the mouse hits a wall, and
    // the handler sets it down at the start.
    let scene = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/faulty-board.ron");
    let ff = flood_fill_mouse();
    let (_, r) = host(&["--physics", "--scene", scene.to_str().unwrap()], &[&ff]);
    let p = &r["physics"];
    assert!(p["touches"].as_u64().unwrap() >= 1, "{r}");
    let log = r["log"]["tail"].to_string();
    assert!(log.contains("reset acknowledged"), "{log}");
    assert_eq!(r["solved"], true, "{r}");
    // The next run carries mms's 15-point penalty.
    assert!(stat(&r, "total-effective-distance") > stat(&r, "total-distance") / 2.0);
}

#[test]
fn the_flood_fill_mouse_drives_the_physical_robot_cleanly_through_classic_mazes() {
    flood_fill_mouse_on_the_robot(None);
}

#[test]
fn the_race_profile_reads_no_wall_that_is_not_there_for_the_flood_fill_mouse() {
    // With corrections on its turns' lead-ins, `race`'s staircases
    // drifted and the mouse read two walls that are not there.
    let scene = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/default.ron");
    flood_fill_mouse_on_the_robot(Some(scene.to_str().expect("utf-8")));
}

/// The flood-fill mouse on the physical robot (the built-in scene, or
/// `scene`) through every tenth classic maze: clean in 95 %, every wall
/// answer it was given right.
fn flood_fill_mouse_on_the_robot(scene: Option<&str>) {
    let Some(mazes) = every("classic", 10) else {
        return;
    };
    let mazes: Vec<PathBuf> = mazes.into_iter().filter(|m| mms_solvable(m)).collect();
    let ff = flood_fill_mouse();
    let mut all = vec!["mms", "--physics"];
    if let Some(scene) = scene {
        all.extend(["--scene", scene]);
    }
    all.extend(paths(&mazes));
    all.extend(["--jobs", "2", "--", &ff]);
    let o = mousetwin(&all);
    let reports = lines(&o);
    assert_eq!(reports.len(), mazes.len());
    let clean = reports
        .iter()
        .filter(|r| r["solved"] == true && r["physics"]["clean"] == true)
        .count();
    assert!(
        clean * 100 >= reports.len() * 95,
        "{clean} of {} clean\n{}",
        reports.len(),
        stderr(&o)
    );
    // The report counts the wall answers the firmware had read and those
    // the true maze contradicts, each named with its cell and side: none
    // (on the whole classic set none of 294 861, docs/mms.md).
    let count = |k: &str| -> u64 {
        reports
            .iter()
            .map(|r| r["physics"]["walls"][k].as_u64().unwrap())
            .sum()
    };
    for r in &reports {
        let walls = &r["physics"]["walls"];
        let named = walls["wrong_at"].as_array().unwrap();
        assert_eq!(named.len() as u64, walls["wrong"].as_u64().unwrap().min(20));
        assert!(
            named
                .iter()
                .all(|w| w.as_str().unwrap().contains("in the maze"))
        );
    }
    assert!(count("read") > 100 * reports.len() as u64);
    let wrong: Vec<_> = reports
        .iter()
        .flat_map(|r| r["physics"]["walls"]["wrong_at"].as_array().unwrap())
        .collect();
    assert_eq!(count("wrong"), 0, "{wrong:?}");
}

#[test]
fn the_mouse_s_own_view_goes_into_the_logs_and_the_picture() {
    let tmp = temp("logs");
    let dir = tmp.path();
    let (mcap, rrd, svg) = (dir.join("m.mcap"), dir.join("m.rrd"), dir.join("m.svg"));
    let (o, r) = host(
        &[
            "--physics",
            "--mcap",
            mcap.to_str().unwrap(),
            "--rerun",
            rrd.to_str().unwrap(),
            "--picture",
            svg.to_str().unwrap(),
        ],
        &[BIN, "mms-mouse"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&mcap).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let stats = summary.stats.as_ref().expect("statistics");
    let (id, _) = summary
        .channels
        .iter()
        .find(|(_, c)| c.topic == "/mouse/annotations")
        .expect("the annotations channel");
    // Written when they change: at most once a frame, and more than once.
    let n = stats.channel_message_counts[id];
    assert!(n > 1, "{n} annotation messages");
    assert!(std::fs::read(&rrd).unwrap().starts_with(b"RRF"));
    // The picture holds the mouse's step map as cell texts.
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(r["marked"]["texts"].as_u64().unwrap() > 10);
    assert!(
        picture.lines().any(|l| l.trim() == "12"),
        "the step value 12 is drawn"
    );
    // The logs take one maze, and record the physics mode only.
    let o = mousetwin(&[
        "mms",
        "--mcap",
        mcap.to_str().unwrap(),
        "--",
        BIN,
        "mms-mouse",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--physics"), "{}", stderr(&o));
}

#[test]
fn a_maze_file_that_does_not_read_is_reported_with_its_line_and_fails_the_run() {
    let tmp = temp("bad-maze");
    let dir = tmp.path();
    let bad = dir.join("bad.txt");
    std::fs::write(&bad, "o---o\n| x |\n").unwrap();
    let good = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/mazes/twin-2013.txt");
    // Alone: an error naming the file and the line, and no mouse started.
    let o = mousetwin(&["mms", bad.to_str().unwrap(), "--", BIN, "mms-mouse"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("bad.txt:3:1"), "{}", stderr(&o));
    assert!(stdout(&o).is_empty());
    // Beside a good maze: that one runs, and the exit status still fails.
    let o = mousetwin(&[
        "mms",
        bad.to_str().unwrap(),
        good.to_str().unwrap(),
        "--",
        BIN,
        "mms-mouse",
    ]);
    assert!(!o.status.success());
    assert_eq!(lines(&o).len(), 1);
    assert!(stderr(&o).contains("1 maze file(s) could not be read"));
}
