//! The closed loop: the unchanged firmware on the simulated board in the
//! rapier maze, judged from the true pose.

use mousetwin::mazefile::{self, Format};
use mousetwin::scene;
use mousetwin::{grid, twin};

#[test]
fn the_default_scene_searches_and_makes_a_clean_fast_run_on_the_plan() {
    let loaded = scene::builtin();
    let r = twin::run(&loaded).unwrap();
    assert_eq!(r.failure, None);
    assert_eq!(r.outcome, Some("solved"));
    assert_eq!((r.contacts, r.lost_steps), (0, 0));
    assert_eq!(r.fast_path_followed, Some(true));
    let kinds: Vec<_> = r.runs.iter().map(|run| run.kind).collect();
    assert_eq!(kinds.first(), Some(&"search"));
    assert_eq!(kinds.last(), Some(&"fast"));
    // The judge counts the same cells as the brain's plan (the grid twin's
    // fast run with the same settings, the same firmware brain).
    let plan = grid::run(&loaded.maze, loaded.strategy, &grid::Settings::of(&loaded)).unwrap();
    let planned = plan.timed.expect("a fast-run plan").cells;
    assert_eq!(r.runs.last().unwrap().cells, planned);
    // The firmware's map agrees with the maze wherever it knows a wall.
    assert_eq!(r.map_errors, 0);
    // The firmware keeps its accelerations inside the robot file's grip
    // margin (half of μ·g) on straights and in turns, as the judge
    // measures them (10 ms means), in every run and in the whole run.
    let margin = loaded.robot.grip_margin;
    for run in &r.runs {
        assert!(
            run.peak_lateral_mu_g < margin,
            "{}: {}",
            run.kind,
            run.peak_lateral_mu_g
        );
    }
    assert!(r.peak_lateral_mu_g < margin, "{}", r.peak_lateral_mu_g);
    let fast = r.runs.last().unwrap();
    assert!(fast.time_s < r.runs[0].time_s);
    // No run beats the least time physics allows on its path.
    let bound = fast.bound_s.expect("a fast run has its bound");
    assert!(
        bound > 1.0 && fast.time_s > bound,
        "{} s, bound {bound} s",
        fast.time_s
    );
    // Nor the least time at the limits the firmware's motion comes from
    // (the grip margin's share of the grip and the pull-out torque),
    // which is slower than physics' bound.
    let envelope = fast.margin_bound_s.expect("and its envelope");
    assert!(
        envelope > bound && fast.time_s > envelope,
        "{} s, envelope {envelope} s, bound {bound} s",
        fast.time_s
    );
    // Split by the kind of cell, the three times add up to the run's,
    // the envelope's and the bound's, over the cells between the start
    // and the goal; the default maze has straights and staircases.
    let split = fast.split.expect("and its split");
    let parts = split.parts().map(|(_, p)| p);
    let total = |f: fn(&twin::CellTimes) -> f64| parts.iter().map(f).sum::<f64>();
    assert!((total(|p| p.run_s) - fast.time_s).abs() < 1e-6);
    assert!((total(|p| p.envelope_s) - envelope).abs() < 1e-9);
    assert!((total(|p| p.bound_s) - bound).abs() < 1e-9);
    let cells: u32 = parts.iter().map(|p| p.cells).sum();
    assert_eq!(cells, fast.cells - 1);
    assert!(split.straight.cells > 0 && split.staircase.cells > 0);
    for p in parts.iter().filter(|p| p.cells > 0) {
        assert!(p.run_s > p.envelope_s && p.envelope_s > p.bound_s, "{p:?}");
    }
}

#[test]
fn the_sprint_profile_sprints_its_straights_cleanly_inside_the_grip_margin() {
    // The `sprint` profile (corrections on the ramp, sprints to 1950
    // steps/s; the default `sprint-search` has its fast runs) against the
    // `fast` profile (corrections only while cruising): the same search,
    // a fast run on the same plan, clean and faster, its straights nearer
    // their envelope, its accelerations inside the margin.
    let path = mousetwin_tests::repo_root().join("scenes/sprint.ron");
    let sprint = scene::load(&path).unwrap();
    assert_eq!(sprint.scene.profile, "sprint");
    let mut fast = sprint.clone();
    fast.scene.profile = "fast".into();
    let (a, b) = (twin::run(&fast).unwrap(), twin::run(&sprint).unwrap());
    assert!(b.clean(), "{:?}", b.failure);
    assert_eq!(b.fast_path_followed, Some(true));
    let (fa, fb) = (a.runs.last().unwrap(), b.runs.last().unwrap());
    assert_eq!(fa.kind, "fast");
    assert_eq!((fb.kind, fb.cells), ("fast", fa.cells));
    assert!(
        fb.time_s < fa.time_s,
        "{} s against {} s",
        fb.time_s,
        fa.time_s
    );
    let straights = |r: &twin::RunReport| {
        let s = r.split.expect("a split").straight;
        s.run_s / s.envelope_s
    };
    assert!(straights(fb) < straights(fa));
    assert!(b.peak_lateral_mu_g < sprint.robot.grip_margin);
}

/// `quick` and `slow` both searched, `quick` checked: clean, its fast run
/// on the plan, the same cells to the goal as `slow`, inside the grip
/// margin, no stall, never lost. Their search speeds, m/s (slow, quick).
fn search_speeds(slow: &scene::Loaded, quick: &scene::Loaded) -> (f64, f64) {
    let (a, b) = (twin::run(slow).unwrap(), twin::run(quick).unwrap());
    assert!(b.clean(), "{:?}", b.failure);
    assert_eq!(b.fast_path_followed, Some(true));
    let (sa, sb) = (&a.runs[0], &b.runs[0]);
    assert_eq!((sa.kind, sb.kind), ("search", "search"));
    assert_eq!(sb.cells, sa.cells);
    assert!(b.peak_lateral_mu_g < quick.robot.grip_margin);
    assert_eq!(b.mcu.stalls, 0);
    assert_eq!(b.mislocalised_s, None);
    let speed = |r: &twin::RunReport| r.cells as f64 * 0.18 / r.time_s;
    (speed(sa), speed(sb))
}

#[test]
fn the_sprint_search_profile_searches_faster_in_clothoids_and_stays_clean() {
    // `scenes/sprint-search.ron` (the default in sessions 25 to 28): the
    // search in clothoids at 420 steps/s on 50 mm arcs and straights at
    // 650. Against `scenes/sprint.ron` (the same fast runs; the thesis'
    // turn at 300, straights at 400): the same 42 cells to the goal in
    // much less time, the fast run on the plan, every turn clear of the
    // walls, inside the margin.
    let root = mousetwin_tests::repo_root();
    let quick = scene::load(&root.join("scenes/sprint-search.ron")).unwrap();
    assert_eq!(quick.scene.profile, "sprint-search");
    let slow = scene::load(&root.join("scenes/sprint.ron")).unwrap();
    let (slow, quick) = search_speeds(&slow, &quick);
    assert!(quick > 0.4, "{quick} m/s");
    assert!(slow < 0.3, "{slow} m/s");
}

#[test]
fn the_default_race_profile_sprints_its_search_and_keeps_its_place() {
    // The default scene's `race` profile: each straight cell of the
    // search ramps toward 1000 steps/s between edges, its lone turns take
    // the 60 mm arc at 500. Against `scenes/sprint-search.ron` (the same
    // fast runs, a cruising search): the same 42 cells to the goal at
    // least a tenth faster, clean, inside the margin, never lost.
    let race = scene::builtin();
    assert_eq!(race.scene.profile, "race");
    let root = mousetwin_tests::repo_root();
    let cruise = scene::load(&root.join("scenes/sprint-search.ron")).unwrap();
    let (cruise, sprint) = search_speeds(&cruise, &race);
    assert!(sprint > 1.1 * cruise, "{sprint} against {cruise} m/s");
}

#[test]
fn the_same_scene_and_seed_give_the_same_run() {
    let mut loaded = scene::builtin();
    loaded.scene.time_limit_s = 8.0;
    let a = serde_json::to_string(&twin::run(&loaded).unwrap()).unwrap();
    let b = serde_json::to_string(&twin::run(&loaded).unwrap()).unwrap();
    assert_eq!(a, b);
    loaded.scene.seed += 1;
    let c = serde_json::to_string(&twin::run(&loaded).unwrap()).unwrap();
    assert_ne!(a, c, "the seed drives the sensor noise");
}

#[test]
fn the_time_limit_ends_a_run_with_a_clear_failure() {
    let mut loaded = scene::builtin();
    loaded.scene.time_limit_s = 3.0;
    let r = twin::run(&loaded).unwrap();
    assert!(r.maze_time_s <= 3.01, "{}", r.maze_time_s);
    assert!(r.failure.unwrap().contains("time limit"));
}

#[test]
fn a_walled_off_goal_ends_the_search_with_no_path_and_a_failure() {
    let mut loaded = scene::builtin();
    loaded.maze = mazefile::parse(
        "\
o---o---o---o---o
|   |           |
o   o   o---o   o
|   |   | G |   |
o   o   o---o   o
| S |           |
o---o---o---o---o
",
        "walled.txt",
        Format::Mazefiles,
    )
    .unwrap();
    let r = twin::run(&loaded).unwrap();
    assert_eq!(r.outcome, Some("no path"));
    assert!(r.failure.unwrap().contains("no path"));
    assert_eq!(r.contacts, 0);
}

#[test]
fn a_start_cell_that_breaks_the_rules_is_refused_at_the_start_key() {
    // The start cell is open ahead and to the right: the firmware's check
    // of its sensors (walls left and right, open ahead) fails, and the
    // message says that the maze may be the cause.
    let mut loaded = scene::builtin();
    loaded.maze = mazefile::parse(
        "\
o---o---o---o---o
|               |
o   o   o---o   o
|   |   | G     |
o   o   o---o   o
| S             |
o---o---o---o---o
",
        "open-start.txt",
        Format::Mazefiles,
    )
    .unwrap();
    let r = twin::run(&loaded).unwrap();
    assert_eq!(r.outcome, Some("sensor fault"));
    assert!(r.failure.unwrap().contains("start cell breaks that rule"));
    assert!(r.runs.is_empty());
}

#[test]
fn a_maze_with_unknown_walls_is_refused() {
    let mut loaded = scene::builtin();
    let mut text = mousetwin::mazefile::to_kerikun(&loaded.maze).unwrap();
    // Forget one interior wall segment.
    let at = text.find("---").unwrap() + 200;
    let at = text[at..].find("---").unwrap() + at;
    text.replace_range(at..at + 3, " . ");
    loaded.maze = mazefile::parse(&text, "unknown.maze", Format::Kerikun).unwrap();
    let e = twin::run(&loaded).unwrap_err().to_string();
    assert!(e.contains("unknown walls"), "{e}");
}

#[test]
fn a_maze_smaller_than_sixteen_by_sixteen_is_searched_and_run_cleanly() {
    let mut loaded = scene::builtin();
    loaded.maze = mousetwin::maze::generate::generate(8, 8, 3, 0).unwrap();
    let r = twin::run(&loaded).unwrap();
    assert_eq!(r.failure, None);
    assert_eq!((r.contacts, r.lost_steps), (0, 0));
    assert_eq!(r.fast_path_followed, Some(true));
}

#[test]
fn a_half_size_maze_is_driven_at_the_robots_classic_pitch() {
    // The thesis robot is a classic mouse: a 32 × 32 half-size layout is
    // built with 18 cm cells (a 5.76 m square), not shrunk to 9 cm. At
    // search speed 1024 such cells take longer than the 15-minute limit:
    // the run ends there, reported, without a touch.
    let Some(dir) = mousetwin_tests::shared_mazes("halfsize") else {
        return;
    };
    let file = mazefile::read(&dir.join("japan2024hef.txt")).unwrap();
    assert_eq!((file.maze.width(), file.maze.height()), (32, 32));
    // The thesis profile's search, at 200 steps/s (the fast profile's is
    // the next test).
    let mut loaded = scene::builtin();
    loaded.maze = file;
    loaded.scene.profile = "thesis".into();
    let r = twin::run(&loaded).unwrap();
    assert!(
        r.failure.is_none()
            || r.failure.as_deref() == Some("the search did not finish in the time limit"),
        "{:?}",
        r.failure
    );
    assert!((r.maze_time_s - loaded.scene.time_limit_s).abs() < 0.01 || r.failure.is_none());
    assert_eq!((r.contacts, r.lost_steps), (0, 0));
    // 32 cells of 18 cm lie between the start and the far wall.
    let far = r
        .trajectory
        .iter()
        .map(|p| p.x.max(p.y))
        .fold(0.0, f64::max);
    assert!(far > 16.0 * 0.18, "the mouse went {far:.2} m out");
}

#[test]
fn a_half_size_search_decides_in_time_at_the_default_profiles_speed() {
    // A search decision floods a 32 × 32 maze several times. At 400 steps/s
    // its eight steps of look-ahead are 20 ms: when every flood level
    // advanced all 32 rows, the decisions of the optimal search's late
    // phase took 20 ms, the motors ran dry, stopped dead, and the mouse
    // pressed on a wall 738 s in. Now the floods advance only the rows
    // their frontiers touch (docs/physics.md, "MCU time"). At the default
    // profile's 650 steps/s eight steps are 12.3 ms, and a decision here
    // took 12.1 ms: the search decides 15 µs a cell of the maze before
    // the edge (15.4 ms on 32 × 32).
    let Some(dir) = mousetwin_tests::shared_mazes("halfsize") else {
        return;
    };
    let mut loaded = scene::builtin();
    loaded.maze = mazefile::read(&dir.join("japan2024hef.txt")).unwrap();
    assert_eq!(loaded.scene.profile, "race");
    let r = twin::run(&loaded).unwrap();
    assert_eq!(r.mcu.stalls, 0, "{:?}", r.mcu);
    assert!(
        r.mcu.smallest_margin_ms.is_some_and(|m| m > 2.0),
        "{:?}",
        r.mcu
    );
    assert_eq!((r.contacts, r.lost_steps, r.touches), (0, 0, 0));
    // The search proves the maze (back at the start 874 s in, too late in
    // the 15 minutes for the firmware to begin a fast run).
    assert_eq!(r.outcome, Some("solved"));
    assert!(
        matches!(r.failure.as_deref(), None | Some("no fast run was made")),
        "{:?}",
        r.failure
    );
}

/// Counts the `turn:` events a run logs.
#[derive(Default)]
struct TurnEvents(usize);

impl mousetwin::log::record::Recorder for TurnEvents {
    fn begin(&mut self, _: &mousetwin::log::record::RunInfo) {}
    fn frame(&mut self, _: &mousetwin::log::record::Frame) {}
    fn walls(&mut self, _: f64, _: &firmware_core::Maze) {}
    fn steps(&mut self, _: f64, _: &firmware_core::Maze, _: &firmware_core::StepMap) {}
    fn event(&mut self, _: f64, event: &mousetwin::log::record::Event) {
        if let mousetwin::log::record::Event::Turn(_) = event {
            self.0 += 1;
        }
    }
    fn annotations(&mut self, _: f64, _: &mousetwin::mms::annotations::Annotations) {}
    fn finish(&mut self) -> anyhow::Result<()> {
        Ok(())
    }
}

#[test]
fn every_turn_of_the_default_run_is_measured_logged_and_clear_of_the_walls() {
    let loaded = scene::builtin();
    let mut events = TurnEvents::default();
    let r = twin::run_with(
        &loaded,
        twin::Options {
            turns: true,
            recorders: vec![&mut events],
            ..twin::Options::default()
        },
    )
    .unwrap();
    assert_eq!(r.failure, None);
    // The turns measured add up to the judge's count of 90° turns per run.
    for run in &r.runs {
        let quarters: u32 = r
            .turns
            .iter()
            .filter(|t| t.run == run.kind)
            .map(|t| if t.turn == "about" { 2 } else { 1 })
            .sum();
        assert_eq!(quarters, run.turns, "{} run", run.kind);
    }
    assert_eq!(events.0, r.turns.len(), "one `turn:` event a turn");
    for t in &r.turns {
        // A clean run touches nothing: room to the walls in every turn, and
        // the mouse near its line at the cell's edges.
        assert!(t.clearance_mm > 0.0 && t.clearance_mm < 90.0, "{t:?}");
        assert!(
            t.entry_offset_mm.abs() < 20.0 && t.exit_offset_mm.abs() < 20.0,
            "{t:?}"
        );
        assert!(
            t.entry_heading_deg.abs() < 10.0 && t.exit_heading_deg.abs() < 10.0,
            "{t:?}"
        );
        assert!(t.peak_lateral_mu_g <= r.peak_lateral_mu_g + 1e-12);
    }
    // Measuring observes and never steers: the same run without it.
    let plain = twin::run(&loaded).unwrap();
    let mut measured = serde_json::to_value(&r).unwrap();
    measured.as_object_mut().unwrap().remove("turns");
    assert_eq!(serde_json::to_value(&plain).unwrap(), measured);
}

#[test]
fn the_main_loop_takes_mcu_time_and_a_slow_one_misses_its_deadlines() {
    let loaded = scene::builtin();
    let r = twin::run(&loaded).unwrap();
    // The shipped model: the time plan of a 16 × 16 maze takes
    // milliseconds; every decision is released before its motion runs out.
    assert_eq!(r.mcu.stalls, 0);
    assert!(r.mcu.passes >= 50, "{:?}", r.mcu);
    assert!(r.mcu.longest_pass_ms > 5.0, "{:?}", r.mcu);
    let margin = r.mcu.smallest_margin_ms.expect("releases to moving motors");
    assert!(margin > 5.0, "{:?}", r.mcu);
    // The same firmware on an MCU a hundred times slower (0.5 MHz): a search
    // decision then takes longer than the eight steps it has.
    let mut slow = scene::builtin();
    let m = &mut slow.robot.mcu;
    for c in [
        &mut m.cycles_per_row,
        &mut m.cycles_per_cell,
        &mut m.cycles_per_straight,
        &mut m.cycles_per_pass,
    ] {
        *c *= 100;
    }
    slow.scene.time_limit_s = 20.0;
    let s = twin::run(&slow).unwrap();
    assert!(s.mcu.stalls > 0, "{:?}", s.mcu);
    assert!(s.mcu.longest_pass_ms > 40.0, "{:?}", s.mcu);
    // Each stall stops the mouse dead: in the same 20 s it drives less.
    let travelled = |rep: &twin::TwinReport| {
        let t = &rep.trajectory;
        t.windows(2)
            .map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y))
            .sum::<f64>()
    };
    let mut quick = scene::builtin();
    quick.scene.time_limit_s = 20.0;
    let q = twin::run(&quick).unwrap();
    assert_eq!(q.mcu.stalls, 0);
    assert!(
        travelled(&s) < travelled(&q),
        "{} m against {} m",
        travelled(&s),
        travelled(&q)
    );
}

#[test]
fn a_fast_runs_sprint_into_the_goal_is_steered_and_ends_clean() {
    // The last straight of a fast run stops on the goal's front wall and
    // can be many cells long. Without posture on it, these three classic
    // mazes' fast runs drifted 2–4° for up to seven cells into a side
    // wall; the rest of their runs was clean.
    let Some(dir) = mousetwin_tests::shared_mazes("classic") else {
        return;
    };
    let names = ["alljapan-033-2012-frsh-fin.txt", "supo3.txt", "tricky.txt"];
    let reports: Vec<(&str, twin::TwinReport)> = std::thread::scope(|s| {
        let runs: Vec<_> = names
            .iter()
            .map(|name| {
                let path = dir.join(name);
                s.spawn(move || {
                    let mut loaded = scene::builtin();
                    loaded.maze = mazefile::read(&path).expect("a shared maze reads");
                    (*name, twin::run(&loaded).expect("a solvable maze runs"))
                })
            })
            .collect();
        runs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (name, r) in reports {
        assert_eq!(r.failure, None, "{name}");
        assert_eq!(
            (r.contacts, r.lost_steps, r.fast_path_followed),
            (0, 0, Some(true)),
            "{name}"
        );
        assert_eq!(r.runs.last().map(|run| run.kind), Some("fast"), "{name}");
    }
}
