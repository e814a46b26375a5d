//! Faults injected on the board's side of the default scene, and what the
//! firmware and the twin make of them: the mouse finishes, or it stops on
//! its own without touching a wall, and the report says what happened.

use firmware_core::{Dir, Maze, Side, StepMap};
use mousetwin::fault::{Dropped, Faults, Glints, Slippery, Stuck};
use mousetwin::log::record::{Event, Frame, Recorder, RunInfo};
use mousetwin::scene::{self, Loaded};
use mousetwin::study::batch;
use mousetwin::twin::{self, Options, TwinReport};

fn with(faults: Faults, touches: u8) -> Loaded {
    let mut loaded = scene::builtin();
    loaded.scene.faults = faults;
    loaded.scene.touches = touches;
    loaded
}

fn run(faults: Faults, touches: u8) -> TwinReport {
    twin::run(&with(faults, touches)).unwrap()
}

/// `loaded` run once with each of the sensors' `seeds`, in parallel: a
/// run under faults is chaotic, and one seed is one draw.
fn over_seeds(loaded: &Loaded, seeds: &[u64]) -> Vec<TwinReport> {
    std::thread::scope(|s| {
        let runs: Vec<_> = seeds
            .iter()
            .map(|&seed| {
                s.spawn(move || {
                    let mut loaded = loaded.clone();
                    loaded.scene.seed = seed;
                    twin::run(&loaded).unwrap()
                })
            })
            .collect();
        runs.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

/// The competition went as without faults: solved, a fast run on the
/// plan, no wall touched, the firmware's map right wherever it knows it.
fn assert_clean(r: &TwinReport) {
    assert_eq!(r.failure, None);
    assert_eq!(r.outcome, Some("solved"));
    assert_eq!(r.fast_path_followed, Some(true));
    assert_eq!(r.contacts, 0);
    assert_eq!(r.map_errors, 0);
}

/// The mouse stopped by itself: the firmware ended the search for a reason
/// it can name, no wall was pressed on, and the mouse is at rest.
fn assert_stopped_safely(r: &TwinReport, outcomes: &[&str]) {
    let outcome = r.outcome.expect("the firmware ended the search");
    assert!(outcomes.contains(&outcome), "{outcome}: {:?}", r.failure);
    assert_eq!(
        r.failure.as_deref(),
        Some(format!("the search ended: {outcome}").as_str())
    );
    // No wall touched on the way to the stop (a crash would have been the
    // failure above; this is any contact at all).
    assert_eq!(r.contacts, 0, "{:?}", r.failure);
    // The twin watches the mouse to rest once the firmware is done.
    let [a, .., b] = &r.trajectory[r.trajectory.len() - 4..] else {
        unreachable!()
    };
    let moved = (a.x - b.x).hypot(a.y - b.y);
    assert!(moved < 1e-4, "still moving: {moved} m in the last 30 ms");
}

/// The share of the five receivers' samples (833 a second each) that the
/// run lost to dropouts.
fn dropout_share(r: &TwinReport) -> f64 {
    r.injected.dropouts as f64 / (r.maze_time_s * 833.0 * 5.0)
}

#[test]
fn ir_noise_and_dropouts_leave_the_map_right_and_the_run_clean() {
    let r = run(
        Faults {
            ir_noise_mm: 4.0,
            ir_dropout: 0.05,
            ..Faults::default()
        },
        0,
    );
    // About one sample in twenty of each of five sensors.
    let share = dropout_share(&r);
    assert!((0.04..0.06).contains(&share), "{share}");
    assert_clean(&r);
}

#[test]
fn one_burst_in_ten_lost_leaves_the_run_clean() {
    // A side receiver's "no wall" needs both its levels to read nothing,
    // and the front's edge distance is taken once a straight: without
    // those the dropouts fake post edges and re-detect the front wall, and
    // this run brushes walls four times.
    let r = run(
        Faults {
            ir_dropout: 0.10,
            ..Faults::default()
        },
        0,
    );
    let share = dropout_share(&r);
    assert!((0.09..0.11).contains(&share), "{share}");
    assert_clean(&r);
}

#[test]
fn false_walls_seen_for_a_moment_do_not_change_the_map() {
    // 20 ms is 8 wall reads: under 3/8 of the vote's readings after a
    // turn (measured on `sprint`'s search at 400 steps/s: most often 29,
    // 3/8 of them 11; at the fewest seen, 21, about 3/8; at 30 ms, beyond
    // 3/8 even of a full 32, that run ended stuck at 64 s, at rest;
    // docs/faults.md). The default's faster search is clean with them too.
    let every_s = 1.0;
    let r = run(
        Faults {
            glints: Some(Glints {
                every_s,
                for_ms: 20.0,
            }),
            ..Faults::default()
        },
        0,
    );
    // The glints came at their rate over the whole competition.
    let expected = r.maze_time_s / every_s;
    assert!(
        r.injected.glints as f64 > 0.7 * expected,
        "{:?} in {} s",
        r.injected,
        r.maze_time_s
    );
    assert_clean(&r);
}

fn stuck(sensor: &str, on: bool, from_s: f64) -> Faults {
    Faults {
        stuck: vec![Stuck {
            sensor: sensor.into(),
            on,
            from_s,
        }],
        ..Faults::default()
    }
}

#[test]
fn a_receiver_stuck_from_power_up_keeps_the_mouse_at_the_start() {
    for (sensor, on) in [("U1", false), ("U5", false), ("U3", true)] {
        let r = run(stuck(sensor, on, 0.0), 0);
        assert_eq!(r.outcome, Some("sensor fault"), "{sensor}");
        assert!(r.runs.is_empty());
        let (first, last) = (r.trajectory[0], *r.trajectory.last().unwrap());
        // The vote at rest after the key takes 77 ms (64 IR periods), then
        // the firmware stops at once; the twin watches it to rest.
        assert!(r.maze_time_s < 0.2, "{sensor}: {} s", r.maze_time_s);
        assert!(
            (first.x - last.x).hypot(first.y - last.y) < 1e-4,
            "{sensor} moved"
        );
    }
}

#[test]
fn a_wall_receiver_that_sticks_during_the_search_mostly_stops_the_mouse_safely() {
    // Ten moments of the search, each wall receiver stuck: the firmware
    // can tell only where its map already holds the wall the receiver
    // gets wrong. On new ground a side receiver stuck off opens the side
    // it looks at, and the search may turn into that wall: measured, 23
    // of these 30 stop safely and 7 crash (the session-16 firmware, at
    // 200 steps/s, 20 and 10; docs/faults.md).
    let mut safe = 0;
    for from_s in [5.0, 8.0, 10.0, 12.0, 15.0, 18.0, 20.0, 22.0, 25.0, 28.0] {
        for (sensor, on) in [("U1", true), ("U5", false), ("U3", true)] {
            let r = run(stuck(sensor, on, from_s), 0);
            assert!(r.injected.stuck_samples > 0);
            let failure = r.failure.clone().expect("never clean");
            if failure.starts_with("crash") {
                continue;
            }
            // A map the receiver made wrong may close every way on.
            assert_stopped_safely(&r, &["lost", "stuck", "no path"]);
            safe += 1;
        }
    }
    assert!(safe >= 20, "{safe} of 30 stopped safely");
}

#[test]
fn a_diagonal_receiver_stuck_on_never_puts_the_mouse_into_a_wall() {
    // A stuck "too close on the left" is believed only while the left
    // wall reads near, so the mouse rode 8 mm right of the centre line,
    // where the left wall reads far and pulls it back, its heading
    // swinging by up to 10°: in 3 of 12 seeds of the sensors' noise a wall
    // went into the map that is not in the maze, and 3 ended stuck. Found
    // stuck after a cell and a half of the search's straight, it was
    // still believed in the turns around the goal, 20 s in, where no
    // straight is that long: three of these four searches ended stuck or
    // lost. Now a diagonal that reads close while its side's wall reads
    // far (the mouse cannot be both) is found stuck too: clean, the map
    // right, on both diagonals (docs/faults.md). The sprinting search
    // (`race`) has no cell and a half of straight between its turns, and
    // the run of "close" reads used to end at every arc: stuck on from
    // 20 s, U4 steered each short straight until the search ended stuck
    // (seed 1). Now an arc pauses the run instead.
    for sensor in ["U2", "U4"] {
        let reports = over_seeds(&with(stuck(sensor, true, 20.0), 0), &[2013, 1, 2, 3]);
        for r in &reports {
            assert!(r.injected.stuck_samples > 0);
            assert_clean(r);
        }
    }
}

/// `steps` pulses to `motor` dropped `at_s` into the search.
fn dropped_at(at_s: f64, motor: &str, steps: u32) -> Faults {
    Faults {
        dropped_steps: vec![Dropped {
            at_s,
            motor: motor.into(),
            steps,
        }],
        ..Faults::default()
    }
}

#[test]
fn steps_dropped_for_a_whole_cell_are_seen_by_the_twin_and_often_by_the_firmware() {
    // 180 mm at 0.785 mm a step: the mouse is a cell behind. Whether the
    // firmware can tell depends on where: only walls its map already
    // holds can contradict what it reads. At each of these moments of
    // the search the twin reports the mouse off at the next cell edge;
    // (or the firmware stops before that edge), the competition never ends
    // cleanly; when no wall was hit, the firmware stopped by itself (lost
    // or stuck); and in some it did.
    let mut noticed = 0;
    // (Moments of the default scene's search, which takes it to the goal
    // by 17.0 s, and home for the fast run, which sets off at 37.4 s.)
    for at_s in [5.0, 10.0, 15.0, 22.0, 30.0, 35.0] {
        let r = run(dropped_at(at_s, "both", 229), 0);
        // (A run that ends first has fewer pulses left to drop.)
        assert!(
            (1..=2 * 229).contains(&r.injected.dropped_steps),
            "{:?}",
            r.injected
        );
        // The twin sees it off at the next cell edge, unless the firmware
        // stopped itself before it got there.
        match r.mislocalised_s {
            Some(off) => assert!(
                (at_s..at_s + 2.0).contains(&off),
                "{at_s} s: off at {off} s"
            ),
            None => assert!(
                r.maze_time_s < at_s + 2.0 && r.contacts == 0,
                "{at_s} s: {r:?}"
            ),
        }
        let failure = r.failure.clone().expect("never clean");
        if r.contacts == 0 {
            assert_stopped_safely(&r, &["lost", "stuck"]);
            noticed += 1;
        } else {
            // A crash, or the firmware's own stop after touching a wall on
            // the way to it (the report counts the contacts either way).
            let stopped = ["lost", "stuck"].map(|o| format!("the search ended: {o}"));
            assert!(
                failure.starts_with("crash") || stopped.contains(&failure),
                "{at_s} s: {failure}"
            );
        }
    }
    assert!(noticed >= 2, "the firmware noticed {noticed} of 6");
}

#[test]
fn slip_beyond_the_posture_correction_is_noticed_and_the_mouse_stops() {
    // The thesis profile on a tenth of the grip for the first 10 s: the
    // wheels spin as the mouse sets off (its 0.79 m/s² against 0.69 m/s²),
    // and it falls behind. (The fast profile's search accelerates at the
    // grip margin, 3.43 m/s², and on floors below it, under 0.5 of the
    // grip, it cannot keep its steps: at 0.1–0.2 it crashes; docs/faults.md.)
    let mut loaded = with(
        Faults {
            slippery: vec![Slippery {
                from_s: 0.0,
                for_s: 10.0,
                grip: 0.1,
            }],
            ..Faults::default()
        },
        0,
    );
    loaded.scene.profile = "thesis".into();
    let r = twin::run(&loaded).unwrap();
    assert!(r.peak_slip_m_s > 0.3);
    assert!(r.mislocalised_s.is_some());
    assert_stopped_safely(&r, &["lost", "stuck"]);
}

/// Records the firmware's known sides at each map change, the touches
/// and the dropout guard's events.
#[derive(Default)]
struct Known {
    maps: Vec<(f64, usize)>,
    touches: Vec<f64>,
    guarded: Vec<(f64, String)>,
}

impl Recorder for Known {
    fn begin(&mut self, _: &RunInfo) {}
    fn frame(&mut self, _: &Frame) {}
    fn walls(&mut self, t_s: f64, maze: &Maze) {
        let known = maze
            .cells()
            .flat_map(|c| Dir::ALL.map(|d| maze.side(c, d)))
            .filter(|&s| s != Side::Unknown)
            .count();
        self.maps.push((t_s, known));
    }
    fn steps(&mut self, _: f64, _: &Maze, _: &StepMap) {}
    fn event(&mut self, t_s: f64, event: &Event) {
        match event {
            Event::Touch(..) => self.touches.push(t_s),
            Event::Guarded(_) => self.guarded.push((t_s, event.describe().1)),
            _ => {}
        }
    }
    fn annotations(&mut self, _: f64, _: &mousetwin::mms::annotations::Annotations) {}
    fn finish(&mut self) -> anyhow::Result<()> {
        Ok(())
    }
}

#[test]
fn a_touch_puts_the_mouse_back_the_firmware_keeps_its_map_and_the_bonus_is_lost() {
    // 40 steps dropped on the left wheel turn the mouse 25° into a wall,
    // 16 s into the search to the goal.
    let faults = dropped_at(16.0, "left", 40);
    let without = run(faults.clone(), 0);
    assert!(
        without
            .failure
            .as_deref()
            .unwrap_or("")
            .starts_with("crash"),
        "{:?}",
        without.failure
    );

    let mut known = Known::default();
    let r = twin::run_with(
        &with(faults, 3),
        Options {
            recorders: vec![&mut known],
            ..Options::default()
        },
    )
    .unwrap();
    assert_eq!(r.failure, None);
    assert_eq!(r.touches, 1);
    assert_eq!(known.touches.len(), 1);
    // The map is kept: at most the walls of the last four cells (3 sides
    // each, counted from both cells) are forgotten at the touch.
    let t = known.touches[0];
    let before = known.maps.iter().rev().find(|m| m.0 <= t).unwrap().1;
    let after = known.maps.iter().find(|m| m.0 > t).unwrap().1;
    assert!(before > 100, "{before} sides known at the touch");
    assert!(after + 4 * 3 * 2 >= before, "{before} → {after}");
    // Runs after the touch are timed from the start again, without the
    // 10 s bonus: score = run time + maze time / 30.
    let fast = r.runs.last().unwrap();
    assert_eq!(fast.kind, "fast");
    assert!(fast.touched);
    let end = fast.start_s + fast.time_s;
    assert!((fast.score_s - (fast.time_s + end / 30.0)).abs() < 1e-9);
    assert!(r.runs.iter().all(|run| run.start_s > t && run.touched));
}

#[test]
fn touches_run_out_and_a_mouse_that_stays_lost_ends_at_rest() {
    // 5 s in: one of the moments the firmware notices (see above).
    let faults = dropped_at(5.0, "both", 229);
    // A cell off for a long time, the mouse wrote walls into the wrong
    // cells; the brain forgets only the last four at each touch, so it
    // finds itself lost again until the handler's touches are spent.
    let r = run(faults, 2);
    assert_eq!(r.touches, 2);
    assert_stopped_safely(&r, &["lost"]);
}

#[test]
fn the_shipped_faulty_board_scene_gives_the_same_run_twice() {
    let path = mousetwin_tests::repo_root().join("scenes/faulty-board.ron");
    let loaded = scene::load(&path).unwrap();
    let a = twin::run(&loaded).unwrap();
    let b = twin::run(&loaded).unwrap();
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
    // It recovers from its crash with one touch, as its comment says.
    assert_eq!((a.touches, a.failure.as_deref()), (1, None));
    assert!(a.injected.dropouts > 0 && a.injected.glints > 0);
}

#[test]
fn one_burst_in_five_lost_on_a_corridor_without_posts_leaves_the_search_clean() {
    // japan2013ef's search starts up a 13-cell corridor with no post the
    // side receivers could fix the mouse on. At 20 % dropouts near levels
    // lost in pairs read "too far" and ask for corrections, and each skip
    // the thesis makes costs the body less than the half step the
    // firmware counts: the mouse ended 26 mm ahead of its count and
    // crashed 17 s in. Read steady and made as lags, they leave the search
    // run to the goal clean, whatever the dropouts' stream. (What comes
    // after it, the exploring and the fast run, is clean at 20 % in about
    // 19 runs of 20 over the classic mazes, and in about 5 of 6 on this
    // maze: a change in the main loop's timing moves which ones;
    // docs/faults.md, "Dropouts over many seeds".)
    let Some(dir) = mousetwin_tests::shared_mazes("classic") else {
        return;
    };
    let mut loaded = with(
        Faults {
            ir_dropout: 0.2,
            ..Faults::default()
        },
        0,
    );
    loaded.maze = mousetwin::mazefile::read(&dir.join("japan2013ef.txt")).unwrap();
    let reports = over_seeds(&loaded, &[2013, 1, 2, 3]);
    for r in &reports {
        assert!(r.injected.dropouts > 100_000, "{:?}", r.injected);
        let search = r.runs.iter().find(|run| run.kind == "search");
        let search = search.unwrap_or_else(|| panic!("no search run: {:?}", r.failure));
        assert_eq!((search.contacts, search.lost_steps), (0, 0), "{r:?}");
        // Not off where it believes it is before the goal (the twin's
        // check at every cell edge).
        let goal_s = search.start_s + search.time_s;
        assert!(r.mislocalised_s.is_none_or(|t| t > goal_s), "{r:?}");
    }
}

#[test]
fn the_sprint_fast_runs_are_guarded_when_the_side_receivers_drop_out() {
    // The default scene's `race` profile has the `sprint` profile's
    // fast runs: they correct on the ramp and sprint to
    // 1950 steps/s; at 20 % dropouts its posture misses what it needs at
    // that speed. Its firmware counts the side receivers' readings of the
    // walls its search found: healthy, it misses none and sprints; at
    // 20 % it misses a fifth of them and drives its fast run as the
    // `fast` profile does, sprinting no faster than 1400 steps/s.
    let healthy = scene::builtin();
    assert_eq!(healthy.scene.profile, "race");
    let mut dropping = healthy.clone();
    dropping.scene.faults.ir_dropout = 0.2;
    let logged = |loaded: &Loaded| {
        let mut known = Known::default();
        let options = Options {
            recorders: vec![&mut known],
            ..Options::default()
        };
        let r = twin::run_with(loaded, options).unwrap();
        (r, known.guarded)
    };
    let ((a, a_log), (b, b_log)) = std::thread::scope(|s| {
        let a = s.spawn(|| logged(&healthy));
        let b = s.spawn(|| logged(&dropping));
        (a.join().unwrap(), b.join().unwrap())
    });
    // The logs say so once, as the fast run sets off.
    assert!(a_log.is_empty(), "{a_log:?}");
    let fast = b.runs.iter().rfind(|run| run.kind == "fast").unwrap();
    assert_eq!(b_log.len(), 1, "{b_log:?}");
    let (t, line) = &b_log[0];
    assert!(
        *t <= fast.start_s && *t > fast.start_s - 1.0,
        "{t} {}",
        fast.start_s
    );
    assert!(line.starts_with("fast runs guarded: "), "{line}");
    assert_clean(&a);
    assert!(a.receivers.wall_reads > 1000, "{:?}", a.receivers);
    assert_eq!((a.receivers.missed, a.receivers.guarded), (0, false));
    assert_clean(&b);
    let missed = b.receivers.missed_share().unwrap();
    assert!((0.17..0.23).contains(&missed), "{missed}");
    assert!(b.receivers.guarded);
    // Unguarded the fast run's straights reach 1.53 m/s (1950 steps/s);
    // guarded, no more than 1.10 m/s (1400 steps/s).
    let top = |r: &TwinReport| {
        let fast = r.runs.iter().rfind(|run| run.kind == "fast").unwrap();
        // The trajectory's poses are 10 ms apart, the first at 0.
        let from = (fast.start_s / 0.01) as usize;
        let to = ((fast.start_s + fast.time_s) / 0.01) as usize;
        r.trajectory[from..to]
            .windows(2)
            .map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y) / 0.01)
            .fold(0.0, f64::max)
    };
    assert!(top(&a) > 1.3, "{}", top(&a));
    assert!(top(&b) < 1.15, "{}", top(&b));
    // A batch's summary counts the guarded mazes.
    let lines: Vec<_> = [&healthy, &dropping]
        .iter()
        .map(|l| batch::run_loaded(l, "twin-2013.txt", None, false).unwrap())
        .collect();
    let s = batch::Summary::of(&lines);
    assert_eq!((s.clean, s.guarded), (2, 1));
}
