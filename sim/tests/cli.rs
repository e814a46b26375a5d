//! The `mousetwin` command line, run as a user runs it.

mod common;

use std::process::Command;

use common::{mousetwin, shared, stderr, stdout};

fn temp(name: &str) -> tempfile::TempDir {
    common::temp("cli", name)
}

#[test]
fn solve_on_the_embedded_default_maze_prints_counts_and_the_path() {
    let o = mousetwin(&["solve"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("outcome: solved"), "{out}");
    assert!(out.contains("cells walked in the whole search:"));
    assert!(out.contains("proven"));
    assert!(out.lines().any(|l| l.contains('*')), "the path is drawn");
    assert!(out.lines().any(|l| l.starts_with("| S |")));
}

#[test]
fn every_command_has_help() {
    for args in [
        vec!["--help"],
        vec!["solve", "--help"],
        vec!["compare", "--help"],
        vec!["maze", "--help"],
        vec!["maze", "generate", "--help"],
        vec!["maze", "validate", "--help"],
        vec!["maze", "convert", "--help"],
        vec!["bench", "search", "--help"],
        vec!["bench", "realtime", "--help"],
        vec!["batch", "--help"],
        vec!["sweep", "--help"],
        vec!["run", "--help"],
        vec!["validate", "--help"],
        vec!["report", "--help"],
    ] {
        let o = mousetwin(&args);
        assert!(o.status.success(), "{args:?}");
        assert!(stdout(&o).contains("Usage"), "{args:?}");
    }
}

#[test]
fn bad_input_fails_with_a_located_message() {
    let tmp = temp("bad");
    let dir = tmp.path();
    let bad = dir.join("bad.txt");
    std::fs::write(&bad, "o---o---o\n|   |   |\no---x---o\n").unwrap();
    let o = mousetwin(&["solve", bad.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(err.contains("bad.txt:3:5: expected a post 'o'"), "{err}");
    let o = mousetwin(&["solve", "--algorithm", "astar"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("flood-centripetal"),
        "lists the algorithms"
    );
    let o = mousetwin(&["solve", dir.join("none.txt").to_str().unwrap()]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(err.contains("none.txt"), "{err}");
    // The cause once, not once more as the error's source.
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
    let o = mousetwin(&["validate", dir.join("none.ron").to_str().unwrap()]);
    let err = stderr(&o);
    assert!(!o.status.success() && err.contains("none.ron"), "{err}");
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
    // A problem of the maze as a whole names the file, no line 0 or column 0.
    let one = dir.join("one.txt");
    std::fs::write(&one, "o---o\n| S |\no---o\n").unwrap();
    let o = mousetwin(&["maze", "validate", one.to_str().unwrap()]);
    let err = stderr(&o);
    assert!(!o.status.success(), "{err}");
    assert!(
        err.contains(&format!("{}: expected a maze whose centre", one.display())),
        "{err}"
    );
}

#[test]
fn generate_validate_convert_and_compare_work_together() {
    let tmp = temp("flow");
    let dir = tmp.path();
    let a = dir.join("a.txt");
    let o = mousetwin(&["maze", "generate", "--seed", "5", "-o", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = mousetwin(&["maze", "validate", "--strict", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stdout(&o));
    assert_eq!(stdout(&o).matches("ok  ").count(), 7);
    let k = dir.join("b.maze");
    let o = mousetwin(&["maze", "convert", a.to_str().unwrap(), k.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&k).unwrap().starts_with("+---"));
    let o = mousetwin(&[
        "compare",
        dir.to_str().unwrap(),
        "--format",
        "json",
        "--algorithms",
        "optimal,dfs",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(
        doc["runs"].as_array().unwrap().len(),
        4,
        "2 mazes × 2 algorithms"
    );
    assert_eq!(doc["summary"][0]["algorithm"], "optimal");
    assert_eq!(doc["summary"][0]["shortest"], 2);
    let o = mousetwin(&["compare", dir.to_str().unwrap(), "--format", "csv"]);
    assert_eq!(stdout(&o).lines().count(), 1 + 2 * 5);
    // A broken rule makes --strict fail.
    let open = dir.join("open.txt");
    std::fs::write(
        &open,
        "o---o---o\n|       |\no   o   o\n| S     |\no---o---o\n",
    )
    .unwrap();
    let o = mousetwin(&["maze", "validate", "--strict", open.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stdout(&o).contains("warn"));
}

#[test]
fn compare_on_the_shared_classic_mazes_reports_two_unsolvable() {
    let Some(dir) = shared("classic") else {
        return;
    };
    let o = mousetwin(&[
        "compare",
        dir.to_str().unwrap(),
        "--algorithms",
        "optimal",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let s = &doc["summary"][0];
    assert_eq!(s["no_path"], 2);
    assert_eq!(s["solved"], s["shortest"]);
}

#[test]
fn run_on_the_default_scene_reports_both_runs_and_exits_zero() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/default.ron");
    let o = mousetwin(&["run", scene, "--headless"]);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    assert!(out.lines().any(|l| l.starts_with("search ")), "{out}");
    assert!(out.lines().any(|l| l.starts_with("fast ")), "{out}");
    assert!(out.contains("result: ok"), "{out}");
    // --turns adds the turn table: as many rows as it says, a row a turn.
    let o = mousetwin(&["run", scene, "--headless", "--turns"]);
    let out = stdout(&o);
    let said: usize = out
        .lines()
        .find_map(|l| l.strip_prefix("turns: "))
        .and_then(|l| l.split(' ').next())
        .and_then(|n| n.parse().ok())
        .expect("a turns line");
    let rows = out
        .lines()
        .filter(|l| l.starts_with("search ") || l.starts_with("fast "))
        .filter(|l| l.contains("left") || l.contains("right") || l.contains("about"))
        .count();
    assert!(said > 0 && rows == said, "{out}");
    let o = mousetwin(&["run", scene, "--headless", "--turns", "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(json["turns"].as_array().map(Vec::len), Some(said));
}

#[test]
fn run_fails_with_a_located_message_on_a_bad_scene_and_non_zero_on_no_path() {
    let tmp = temp("scene");
    let dir = tmp.path();
    let scene = dir.join("s.ron");
    std::fs::write(&scene, "(maze: \"m.txt\", robot: 3)").unwrap();
    let o = mousetwin(&["run", scene.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("s.ron:1:"), "{}", stderr(&o));

    let maze = dir.join("walled.txt");
    std::fs::write(
        &maze,
        "o---o---o---o---o\n|   |           |\no   o   o---o   o\n|   |   | G |   |\no   o   o---o   o\n| S |           |\no---o---o---o---o\n",
    )
    .unwrap();
    let o = mousetwin(&["run", "--maze", maze.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stdout(&o).contains("no path"), "{}", stdout(&o));
}

#[test]
fn validate_passes_on_the_default_robot() {
    let o = mousetwin(&["validate"]);
    assert!(o.status.success(), "{}", stdout(&o));
    assert!(stdout(&o).contains("result: ok"));
}

#[test]
fn run_writes_mcap_rerun_and_picture_files() {
    let tmp = temp("logs");
    let dir = tmp.path();
    let (mcap, rrd, svg) = (
        dir.join("run.mcap"),
        dir.join("run.rrd"),
        dir.join("run.svg"),
    );
    let o = mousetwin(&[
        "run",
        "--headless",
        "--mcap",
        mcap.to_str().unwrap(),
        "--rerun",
        rrd.to_str().unwrap(),
        "--picture",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    let bytes = std::fs::read(&mcap).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    assert_eq!(summary.channels.len(), 13);
    // An .rrd file starts with Rerun's magic.
    let rrd = std::fs::read(&rrd).unwrap();
    assert_eq!(&rrd[..4], b"RRF2", "{:?}", &rrd[..8]);
    assert!(rrd.len() > 100_000, "{} bytes", rrd.len());
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..80]);
    assert!(
        svg.contains("search") && svg.contains("fast"),
        "the caption names the runs"
    );
    // The known walls, and the search (blue) and fast run (orange) paths.
    assert!(
        svg.matches("<polyline").count() > 100,
        "the known walls are drawn"
    );
    assert!(
        svg.contains("#143CC8") && svg.contains("#E67800"),
        "both runs' paths are drawn"
    );
}

#[test]
fn ctrl_c_ends_a_logged_run_with_a_finished_mcap_file() {
    let tmp = temp("interrupt");
    let dir = tmp.path();
    let mcap = dir.join("run.mcap");
    // A 32 × 32 maze at the classic pitch: its logged run takes seconds,
    // where the default scene's (since session 17's faster search) ends
    // in about 0.3 s, before the interrupt could come.
    let maze = dir.join("m32.txt");
    let o = mousetwin(&[
        "maze",
        "generate",
        "--width",
        "32",
        "--height",
        "32",
        "--seed",
        "1",
        "-o",
        maze.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let child = Command::new(env!("CARGO_BIN_EXE_mousetwin"))
        .args(["run", "--headless", "--maze", maze.to_str().unwrap()])
        .args(["--mcap", mcap.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Let it get going, then interrupt it as a user at the terminal would.
    std::thread::sleep(std::time::Duration::from_millis(300));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    assert!(
        !o.status.success(),
        "an interrupted run is not a finished competition"
    );
    assert!(stdout(&o).contains("interrupted"), "{}", stdout(&o));
    let bytes = std::fs::read(&mcap).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    assert_eq!(summary.channels.len(), 13);
    assert!(mcap::MessageStream::new(&bytes).unwrap().all(|m| m.is_ok()));
}

#[test]
fn ctrl_c_stops_a_batch_promptly_keeping_every_finished_line_and_summarising_them() {
    let tmp = temp("batch-interrupt");
    let dir = tmp.path();
    let mazes = dir.join("mazes");
    std::fs::create_dir_all(&mazes).unwrap();
    for seed in 0..12 {
        let path = mazes.join(format!("m{seed}.txt"));
        let o = mousetwin(&[
            "maze",
            "generate",
            "--seed",
            &seed.to_string(),
            "-o",
            path.to_str().unwrap(),
        ]);
        assert!(o.status.success());
    }
    let lines = dir.join("lines.jsonl");
    let child = Command::new(env!("CARGO_BIN_EXE_mousetwin"))
        .args([
            "batch",
            mazes.to_str().unwrap(),
            "--jobs",
            "1",
            "--output",
            lines.to_str().unwrap(),
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Once the first maze has finished, interrupt it as a user would.
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(&lines).map_or(true, |s| s.lines().count() == 0) {
        assert!(t0.elapsed().as_secs() < 120, "no maze finished in 120 s");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let text = std::fs::read_to_string(&lines).unwrap();
    let finished: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).expect("every line written is whole JSON"))
        .collect();
    assert!(
        !finished.is_empty() && finished.len() < 12,
        "{} lines",
        finished.len()
    );
    assert!(
        finished.iter().all(|l| l["failure"]
            .as_str()
            .is_none_or(|f| !f.contains("interrupted"))),
        "a run cut short is not written as a line"
    );
    let err = stderr(&o);
    assert!(
        err.contains(&format!(
            "interrupted: {} of 12 mazes finished",
            finished.len()
        )),
        "{err}"
    );
    assert!(
        err.contains(&format!("{} mazes (", finished.len())),
        "{err}"
    );
}

#[test]
fn batch_records_every_maze_even_bad_ones_and_shards_split_the_list() {
    let tmp = temp("batch");
    let dir = tmp.path();
    let mazes = dir.join("mazes");
    std::fs::create_dir_all(&mazes).unwrap();
    for seed in ["1", "2"] {
        let f = mazes.join(format!("gen-{seed}.txt"));
        let o = mousetwin(&[
            "maze",
            "generate",
            "--seed",
            seed,
            "-o",
            f.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    // A goal walled off, and a file that is not a maze.
    std::fs::write(
        mazes.join("walled.txt"),
        "o---o---o---o---o\n|   |           |\no   o   o---o   o\n|   |   | G |   |\no   o   o---o   o\n| S |           |\no---o---o---o---o\n",
    )
    .unwrap();
    std::fs::write(mazes.join("broken.txt"), "o---o\n| S x\n").unwrap();

    let out = dir.join("runs.jsonl");
    let o = mousetwin(&[
        "batch",
        mazes.to_str().unwrap(),
        "--jobs",
        "2",
        "--output",
        out.to_str().unwrap(),
    ]);
    // The unreadable file makes the exit status non-zero, after the rest ran.
    assert!(!o.status.success());
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&out)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 4);
    let by = |name: &str| {
        lines
            .iter()
            .find(|l| l["path"].as_str().unwrap().ends_with(name))
            .unwrap()
    };
    for g in ["gen-1.txt", "gen-2.txt"] {
        let l = by(g);
        assert_eq!(l["clean"], true, "{l}");
        assert_eq!(l["runs"].as_array().unwrap().len(), 2, "{l}");
    }
    assert_eq!(by("walled.txt")["solvable"], false);
    assert_eq!(by("walled.txt")["clean"], false);
    let broken = by("broken.txt");
    assert!(broken["solvable"].is_null());
    assert!(
        broken["failure"].as_str().unwrap().contains("broken.txt:"),
        "{broken}"
    );
    let err = stderr(&o);
    assert!(
        err.contains(
            "4 mazes (2 solvable, 1 unreadable): 2 of 2 solvable completed cleanly (100.0 %)"
        ),
        "{err}"
    );
    assert!(err.contains("wall time on 2 threads"), "{err}");

    // Two shards together are the whole batch, each maze once.
    let mut seen = Vec::new();
    for shard in ["0/2", "1/2"] {
        let o = mousetwin(&["batch", mazes.to_str().unwrap(), "--shard", shard]);
        for l in stdout(&o).lines() {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            seen.push(v["path"].as_str().unwrap().to_string());
        }
    }
    seen.sort();
    let mut all: Vec<_> = lines
        .iter()
        .map(|l| l["path"].as_str().unwrap().to_string())
        .collect();
    all.sort();
    assert_eq!(seen, all);
    let o = mousetwin(&["batch", mazes.to_str().unwrap(), "--shard", "2/2"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("0 <= I < N"), "{}", stderr(&o));
}

#[test]
fn sweep_runs_each_value_and_plots_fast_time_against_it() {
    let tmp = temp("sweep");
    let dir = tmp.path();
    let plot = dir.join("sweep.svg");
    let o = mousetwin(&[
        "sweep",
        "--set",
        "robot.profiles.fast.fast_top_speed=600,1000",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let lines: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    let fast = |speed: &str| {
        let l = lines
            .iter()
            .find(|l| l["params"]["robot.profiles.fast.fast_top_speed"] == speed)
            .unwrap();
        assert_eq!(l["clean"], true, "{l}");
        l["runs"].as_array().unwrap().last().unwrap()["time_s"]
            .as_f64()
            .unwrap()
    };
    // A lower top speed makes a slower fast run on the same path.
    assert!(
        fast("600") > fast("1000") + 0.5,
        "{} {}",
        fast("600"),
        fast("1000")
    );
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.contains("mean fast-run time") && svg.contains("failed runs"));

    let o = mousetwin(&["sweep", "--set", "robot.mass_kg=-1"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("mass_kg") && stderr(&o).contains("positive"),
        "{}",
        stderr(&o)
    );
    let o = mousetwin(&["sweep", "--set", "robot.wheels=1"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("no field `wheels`"), "{}", stderr(&o));
}

#[test]
fn output_cut_short_by_a_closed_pipe_ends_quietly() {
    use std::io::Read;
    let Some(dir) = shared("classic") else {
        return;
    };
    // About a megabyte of JSON, far more than a pipe holds.
    let mut child = Command::new(env!("CARGO_BIN_EXE_mousetwin"))
        .args(["compare", dir.to_str().unwrap(), "--format", "json"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Read a little, then close the pipe, as `mousetwin compare … | head` does.
    let mut start = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut start).unwrap();
    assert_eq!(start[0], b'{');
    let o = child.wait_with_output().unwrap();
    let err = stderr(&o);
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn report_draws_a_batch_with_its_failed_maze_and_refuses_a_line_that_is_not_one() {
    let tmp = temp("report");
    let dir = tmp.path();
    let mazes = dir.join("mazes");
    std::fs::create_dir_all(&mazes).unwrap();
    let good = mazes.join("good.txt");
    let o = mousetwin(&[
        "maze",
        "generate",
        "--seed",
        "3",
        "-o",
        good.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Solvable, but its start cell is open to the east: the firmware sees
    // a sensor fault at the start key and the run fails where it stands.
    std::fs::write(
        mazes.join("fault.txt"),
        "o---o---o---o---o\n|               |\no   o---o---o   o\n|   |     G |   |\no   o   o---o   o\n|   |           |\no   o---o---o   o\n| S             |\no---o---o---o---o\n",
    )
    .unwrap();
    let lines = dir.join("runs.jsonl");
    let o = mousetwin(&[
        "batch",
        mazes.to_str().unwrap(),
        "--output",
        lines.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = dir.join("report.svg");
    let o = mousetwin(&[
        "report",
        lines.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("2 mazes, 1 failed"), "{}", stderr(&o));
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(
        picture.contains("search run, 1 clean of 2 solvable"),
        "titles"
    );
    assert!(picture.contains("failures by kind (1)"));
    // The clean maze's fast run carries its bound: the ratio's panel.
    assert!(picture.contains("fast run over its bound, clean mazes"));
    assert!(
        picture.contains("fault.txt: sensor fault"),
        "the failed maze, named"
    );
    assert!(picture.contains("<circle"), "a ring where the run ended");
    // A line that is not a batch line: the file and line, what was expected.
    let bad = dir.join("bad.jsonl");
    std::fs::write(
        &bad,
        format!(
            "{}\nnot json\n",
            std::fs::read_to_string(&lines)
                .unwrap()
                .lines()
                .next()
                .unwrap()
        ),
    )
    .unwrap();
    let o = mousetwin(&[
        "report",
        bad.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains(&format!("{}:2: expected a batch line", bad.display())),
        "{}",
        stderr(&o)
    );
}
