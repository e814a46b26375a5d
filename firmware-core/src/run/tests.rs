//! Unit tests of the run state machine on the mock board.

extern crate std;
use super::*;
use crate::board::{SENSORS, SIDE_FAR, SIDE_NEAR, SIDE_NONE};
use crate::brain::{Move, Strategy, Walls};
use crate::maze::{Cell, CellSet, Dir, Side};
use crate::mock::{MockBoard, THESIS, codes};
use crate::motion::motor::{Motor, Profile};
use crate::motion::queue::{QUEUE, Straight};
use sensing::STEER_MOST;

/// A corridor: walls left and right, open ahead.
const CORRIDOR: Walls = Walls {
    left: true,
    front: false,
    right: true,
};

/// The thesis robot with its fast-run table at the search's speeds, so
/// that the mock's four IR periods a step hold in fast runs too.
const FAST_AT_SEARCH_SPEEDS: Config = Config {
    fast_accel: THESIS.search_accel,
    fast_top_speed: THESIS.search_speed,
    fast_sprint_speed: THESIS.search_speed,
    fast_turn_speed: THESIS.search_speed,
    ..THESIS
};

/// A full wall vote of `walls` at rest: 64 periods, 32 of each level.
fn sense(fw: &mut Firmware, hw: &mut MockBoard, walls: Walls) {
    for _ in 0..64 {
        let detected = hw.receivers(walls);
        fw.on_sensors(detected, hw);
    }
}

/// The start key in `walls`, the vote at rest, and the main loop's pass
/// that sets off (its motion waits for the next pass).
fn press_start(fw: &mut Firmware, hw: &mut MockBoard, walls: Walls) {
    fw.start(hw);
    sense(fw, hw, walls);
    fw.poll(hw);
}

/// The thesis robot's firmware in a 4 × 4 maze with the goal at (0, 3).
fn corridor_firmware(tables: &Tables) -> Firmware<'_> {
    corridor_firmware_of(THESIS, tables)
}

/// [`corridor_firmware`] with the constants `cfg`.
fn corridor_firmware_of(cfg: Config, tables: &Tables) -> Firmware<'_> {
    Firmware::new(cfg, tables, &corridor_search()).unwrap()
}

/// The search of [`corridor_firmware`]: a 4 × 4 maze, the goal at (0, 3).
fn corridor_search() -> SearchConfig {
    let mut goals = CellSet::new();
    goals.insert(Cell::new(0, 3));
    SearchConfig {
        width: 4,
        height: 4,
        start: Cell::new(0, 0),
        heading: Dir::North,
        goals,
        strategy: Strategy::FloodFrl,
        trips: 4,
    }
}

#[test]
fn the_firmware_fits_the_ram_beside_its_stack() {
    let size = core::mem::size_of::<Firmware<'static>>();
    std::println!("firmware: {size} bytes");
    assert!(size <= 6 * 1024 + 512, "firmware takes {size} bytes");
}

#[test]
fn a_straight_start_drives_half_a_cell_to_the_first_decision() {
    let tables = Tables::new(&THESIS);
    let mut fw = corridor_firmware(&tables);
    let mut hw = MockBoard::new(THESIS.timer_hz);
    press_start(&mut fw, &mut hw, CORRIDOR);
    assert_eq!(fw.state(), RunState::Search);
    // The main loop's next pass releases the first move to the motors.
    assert!(hw.due.iter().all(Option::is_none));
    fw.poll(&mut hw);
    let mut ticks = 0;
    // Run only the left motor's interrupts up to the first decision.
    while !fw.decide_now && ticks < 10_000 {
        fw.on_timer(Motor::Left, &mut hw);
        ticks += 1;
    }
    // 90 mm is 114.6 steps; the decision comes LOOKAHEAD steps early.
    assert_eq!(hw.steps[0], 115 - LOOKAHEAD as i64);
}

/// The start key in the corridor and the vote at rest, the left
/// receiver's far (wall) level missing the wall in the first `dropouts`
/// of the 32 periods it is read in (every other one of 64).
fn start_dropping_left(fw: &mut Firmware, hw: &mut MockBoard, dropouts: u16) {
    fw.start(hw);
    let mut dropped = 0;
    for _ in 0..64 {
        let mut sample = hw.receivers(CORRIDOR);
        if hw.settings[0] == 0 && dropped < dropouts {
            sample[0] = false;
            dropped += 1;
        }
        fw.on_sensors(sample, hw);
    }
}

#[test]
fn a_wall_is_seen_in_three_eighths_of_the_last_thirty_two_readings() {
    let tables = Tables::new(&THESIS);
    for (dropouts, fault) in [(0, false), (20, false), (21, true)] {
        let mut fw = corridor_firmware(&tables);
        let mut hw = MockBoard::new(THESIS.timer_hz);
        // The left receiver drops out in `dropouts` of the 32 periods its
        // far (wall) level is read in (every other one of 64): seen in 12
        // of them it is a wall, in 11 the start cell has no left wall, a
        // sensor fault.
        start_dropping_left(&mut fw, &mut hw, dropouts);
        fw.poll(&mut hw);
        fw.poll(&mut hw);
        let want = if fault {
            (RunState::Done, Some(Outcome::SensorFault))
        } else {
            (RunState::Search, None)
        };
        assert_eq!((fw.state(), fw.outcome()), want, "{dropouts} dropouts");
        // A faulty start arms no motor.
        assert_eq!(hw.due.iter().any(Option::is_some), !fault);
    }
}

#[test]
fn the_start_key_during_a_run_is_a_touch_and_the_search_goes_on_from_the_start() {
    let tables = Tables::new(&THESIS);
    let mut fw = corridor_firmware(&tables);
    let mut hw = MockBoard::new(THESIS.timer_hz);
    press_start(&mut fw, &mut hw, CORRIDOR);
    let mut events = 0;
    while fw.brain().position() == Cell::new(0, 0) && events < 100_000 {
        hw.fire_next(&mut fw);
        fw.poll(&mut hw);
        events += 1;
    }
    assert_eq!(fw.brain().position(), Cell::new(0, 1));
    // The handler puts it back: at the start, facing north, searching on
    // (the walls of the last cells read are forgotten, see Brain::restart).
    press_start(&mut fw, &mut hw, CORRIDOR);
    assert_eq!(fw.state(), RunState::Search);
    assert_eq!(fw.brain().heading(), Dir::North);
    let maze = fw.brain().maze();
    assert_eq!(maze.side(Cell::new(0, 0), Dir::West), Side::Wall);
    assert_eq!(
        fw.brain().position(),
        Cell::new(0, 1),
        "it has decided again"
    );
}

#[test]
fn a_move_that_does_not_fit_the_motion_queue_ends_the_run_with_queue_full() {
    let tables = Tables::new(&THESIS);
    let mut fw = corridor_firmware(&tables);
    let mut hw = MockBoard::new(THESIS.timer_hz);
    press_start(&mut fw, &mut hw, CORRIDOR);
    fw.poll(&mut hw);
    // The motors have taken the first move; no timer fires, so every move
    // queued now stays queued: a straight cell each.
    let ahead = Move {
        turn: Rel::Front,
        cells: 1,
    };
    for k in 0..QUEUE {
        fw.queue_move(ahead, End::Cruise);
        assert_eq!(fw.outcome(), None, "{} segments queued", k + 1);
    }
    fw.queue_move(ahead, End::Cruise);
    assert_eq!(
        (fw.state(), fw.outcome()),
        (RunState::Done, Some(Outcome::QueueFull))
    );
    // The motion already queued still runs out: the motors go on.
    assert!(hw.fire_next(&mut fw));
}

#[test]
fn motion_the_main_loop_has_not_released_in_time_is_a_stall() {
    let tables = Tables::new(&THESIS);
    let mut fw = corridor_firmware(&tables);
    let mut hw = MockBoard::new(THESIS.timer_hz);
    press_start(&mut fw, &mut hw, CORRIDOR);
    fw.poll(&mut hw);
    assert_eq!(fw.timing().releases, 1);
    assert_eq!(fw.timing().slack, None, "released at rest");
    // The main loop is busy: the interrupts run the first straight out
    // while the decision asked for LOOKAHEAD steps before its end waits.
    while hw.fire_next(&mut fw) {}
    assert!(fw.decide_now);
    assert_eq!(fw.timing().stalls, 1);
    assert!(hw.due.iter().all(Option::is_none), "both motors stopped");
    // The main loop decides; its next pass releases the move, from rest.
    fw.poll(&mut hw);
    assert_eq!(fw.timing().releases, 1);
    fw.poll(&mut hw);
    assert_eq!(fw.timing().releases, 2);
    assert!(
        hw.due.iter().all(Option::is_some),
        "both motors going again"
    );
    assert_eq!(fw.timing().stalls, 1);
}

#[test]
fn a_decision_released_in_time_leaves_its_deadline_margin() {
    let tables = Tables::new(&THESIS);
    let mut fw = corridor_firmware(&tables);
    let mut hw = MockBoard::new(THESIS.timer_hz);
    press_start(&mut fw, &mut hw, CORRIDOR);
    fw.poll(&mut hw);
    while !fw.decide_now {
        assert!(hw.fire_next(&mut fw));
    }
    // Decided at once and released on the next pass: the reference motor
    // still had (about) LOOKAHEAD steps to go.
    fw.poll(&mut hw);
    fw.poll(&mut hw);
    let (_, steps) = fw.timing().slack.expect("the motors were moving");
    assert!((LOOKAHEAD - 1..=LOOKAHEAD).contains(&steps), "{steps}");
    assert_eq!(fw.timing().stalls, 0);
}

#[test]
fn each_period_reads_one_level_of_each_receiver_on_the_firmwares_schedule() {
    let tables = Tables::new(&THESIS);
    let mut fw = corridor_firmware(&tables);
    let mut hw = MockBoard::new(THESIS.timer_hz);
    let mut asked = std::vec::Vec::new();
    fw.start(&mut hw);
    for _ in 0..4 {
        let detected = hw.receivers(CORRIDOR);
        fw.on_sensors(detected, &mut hw);
        asked.push(hw.settings);
    }
    // Sides alternate far and near, the front its wall and edge levels.
    assert_eq!(asked[0], [1, 0, 1, 0, 1]);
    assert_eq!(asked[1], [0, 0, 0, 0, 0]);
    assert_eq!(asked[2], asked[0]);
    // A code holds the levels of this period and the last: both side
    // levels (the corridor's centred walls, SIDE_NEAR) after two periods.
    assert_eq!(fw.levels(), codes(CORRIDOR));
    // A level not read for two periods is not known: the front's near
    // level was never asked for, so a wall at the stop distance is not
    // seen until a stopping straight asks for it.
    let close = [true; SENSORS];
    fw.on_sensors(close, &mut hw);
    fw.on_sensors(close, &mut hw);
    assert_eq!(fw.levels()[2] & crate::board::FRONT_NEAR, 0);
}

/// Drives the first straight with the walls at each left-motor step from
/// the start (two IR periods after each motor's step, four a step as at
/// search speed) until `done` says so after a step.
fn drive_first_straight<'t>(
    tables: &'t Tables,
    walls: impl Fn(i64) -> Walls,
    done: impl Fn(&Firmware, &MockBoard) -> bool,
) -> (Firmware<'t>, MockBoard) {
    drive_seeing(tables, |step| codes(walls(step)), done)
}

/// [`drive_first_straight`] with the receivers' codes at each left-motor
/// step.
fn drive_seeing<'t>(
    tables: &'t Tables,
    seen: impl Fn(i64) -> [u8; SENSORS],
    done: impl Fn(&Firmware, &MockBoard) -> bool,
) -> (Firmware<'t>, MockBoard) {
    drive(corridor_firmware(tables), |_| {}, seen, done)
}

/// [`drive_seeing`] with the firmware `fw`, and `set_off` applied to it
/// once it has set off.
fn drive<'t>(
    fw: Firmware<'t>,
    set_off: impl FnOnce(&mut Firmware),
    seen: impl Fn(i64) -> [u8; SENSORS],
    done: impl Fn(&Firmware, &MockBoard) -> bool,
) -> (Firmware<'t>, MockBoard) {
    let detect = |step, hw: &MockBoard| hw.detect(seen(step));
    drive_detecting(fw, set_off, detect, done)
}

/// [`drive`] with what the receivers detect in each period, from the
/// left-motor step and the board (the settings asked for).
fn drive_detecting<'t>(
    mut fw: Firmware<'t>,
    set_off: impl FnOnce(&mut Firmware),
    mut detect: impl FnMut(i64, &MockBoard) -> [bool; SENSORS],
    done: impl Fn(&Firmware, &MockBoard) -> bool,
) -> (Firmware<'t>, MockBoard) {
    let mut hw = MockBoard::new(THESIS.timer_hz);
    fw.start(&mut hw);
    for _ in 0..64 {
        let detected = detect(0, &hw);
        fw.on_sensors(detected, &mut hw);
    }
    fw.poll(&mut hw);
    set_off(&mut fw);
    fw.poll(&mut hw);
    loop {
        assert!(hw.fire_next(&mut fw));
        if done(&fw, &hw) {
            return (fw, hw);
        }
        for _ in 0..2 {
            let detected = detect(hw.steps[0], &hw);
            fw.on_sensors(detected, &mut hw);
        }
        fw.poll(&mut hw);
    }
}

/// Whether both motors have made their steps of this interval: the next
/// of each is at least a tenth of a search-speed step away. The wheels'
/// step difference is then their heading's, whichever stepped first.
fn between_steps(hw: &MockBoard) -> bool {
    let tenth = (THESIS.timer_hz / THESIS.search_speed / 10) as u64;
    hw.due.iter().flatten().all(|&t| t > hw.now() + tenth)
}

/// The wheels' step difference once the mouse is 250 steps out on the
/// first straight with these walls.
fn steered_on_first_straight(walls: impl Fn(i64) -> Walls) -> i64 {
    let tables = Tables::new(&THESIS);
    let (_, hw) = drive_first_straight(&tables, walls, |_, hw| {
        between_steps(hw) && hw.steps[0] >= 250
    });
    hw.steps[0] - hw.steps[1]
}

#[test]
fn side_walls_ending_apart_at_one_post_line_turn_the_mouse_back_square() {
    let ending = |left_end: i64, right_end: i64| {
        steered_on_first_straight(|step| Walls {
            left: step < left_end,
            front: false,
            right: step < right_end,
        })
    };
    // Square to the corridor both walls end at the same step: no turn.
    assert_eq!(ending(60, 60), 0);
    // The left wall ends 10 steps (7.9 mm) after the right one: across the
    // 168 mm between the walls the mouse points 2.7° left, which 4 steps
    // fewer on the right wheel (0.625° each on a 72 mm track) take back.
    assert_eq!(ending(70, 60), 4);
    assert_eq!(ending(60, 70), -4);
    // Two different post lines (a cell apart) are not one measurement.
    assert_eq!(ending(60, 60 + 229), 0);
}

#[test]
fn a_wall_ending_on_one_side_and_starting_on_the_other_measure_the_heading_a_post_apart() {
    // The left wall ends at a post's far face, the right one (after a gap
    // from step 20) starts at its near face: square to the corridor they
    // are a wall (12 mm, 15 steps) apart.
    let left_ends_right_starts = |left_end: i64, right_start: i64| {
        steered_on_first_straight(|step| Walls {
            left: step < left_end,
            front: false,
            right: !(20..right_start).contains(&step),
        })
    };
    assert_eq!(left_ends_right_starts(60, 45), 0);
    // 10 steps more apart: 2.7° left, as above.
    assert_eq!(left_ends_right_starts(60, 35), 4);
}

#[test]
fn a_side_wall_missing_for_a_moment_is_no_post_face_for_the_heading() {
    // The left receiver loses its wall for one step (four periods, a
    // dropout of both its levels) 10 steps before the right wall ends: it
    // comes back before a face would have held, so there was no post line
    // to measure a heading on.
    let steered = steered_on_first_straight(|step| Walls {
        left: step != 50,
        front: false,
        right: step < 60,
    });
    assert_eq!(steered, 0);
}

#[test]
fn the_start_key_forgets_a_heading_still_owed() {
    let tables = Tables::new(&THESIS);
    // The left wall ends 10 steps after the right one: 4 corrections owed.
    let walls = |step| Walls {
        left: step < 70,
        front: false,
        right: step < 60,
    };
    let (mut fw, mut hw) = drive_first_straight(&tables, walls, |fw, hw| {
        fw.heading_owed != 0 || hw.steps[0] >= 100
    });
    assert_ne!(fw.heading_owed, 0, "no heading measured");
    // The handler picks the mouse up and sets it down at the start.
    fw.start(&mut hw);
    assert_eq!(fw.heading_owed, 0);
}

#[test]
fn a_side_wall_that_ends_while_the_vote_runs_is_the_post_of_a_late_mouse() {
    let tables = Tables::new(&THESIS);
    // The right wall of the cell being entered, as the first decision
    // reads it, when the right wall ends at `end` (steps from the start).
    // On time it ends at the post, 50 steps (39 mm) before the decision's
    // cell edge at step 115, as the vote begins; the decision is at 107.
    let right_side = |walls: &dyn Fn(i64) -> Walls| {
        let (fw, _) = drive_first_straight(&tables, walls, |fw, hw| {
            fw.brain().maze().side(Cell::new(0, 1), Dir::East) != Side::Unknown || hw.steps[0] > 200
        });
        fw.brain().maze().side(Cell::new(0, 1), Dir::East)
    };
    let ends_at = |end: i64| {
        right_side(&|step| Walls {
            left: true,
            front: false,
            right: step < end,
        })
    };
    assert_eq!(ends_at(65), Side::Open);
    // 35 steps (27 mm) late, most of the vote (the last 32 readings, 16
    // steps at this speed) is of the wall beside the start cell: the
    // readings since the post say the side is open.
    assert_eq!(ends_at(100), Side::Open);
    // A wall missing for one step (four periods) near the decision is no
    // post: the side stays a wall.
    assert_eq!(
        right_side(&|step| Walls {
            left: true,
            front: false,
            right: step != 103,
        }),
        Side::Wall
    );
    // Nor is one missing for the last two steps (eight periods, four of
    // its far level) up to the decision: three far reads lost in a row
    // are one period in 125 at 20 % dropouts.
    assert_eq!(
        right_side(&|step| Walls {
            left: true,
            front: false,
            right: !(105..108).contains(&step),
        }),
        Side::Wall
    );
}

#[test]
fn a_late_mouse_is_put_back_on_its_line_by_the_front_wall_after_the_decision_and_on_the_lead_in() {
    // The front receiver's edge level, 16 mm (20 steps) before the cell
    // edge at step 115 when on time, comes at the steps `edge` gives; the
    // right wall ends at the post into (0, 1), at step 65 on time, at
    // `post` (see `first_arc_start`).
    let arc_start_after = |post: i64, edge: &dyn Fn(i64) -> bool| {
        first_arc_start(THESIS, turn_walls(post, i64::MAX), edge, |_, _, d| d)
    };
    let arc_start = |edge: &dyn Fn(i64) -> bool| arc_start_after(65, edge);
    let on_time = arc_start(&|step| step >= 95);
    // The lead-in is 25 mm, 32 steps, after the edge.
    assert!((145..=149).contains(&on_time), "{on_time}");
    // 12 steps late: the post is passed late, and the level comes after
    // the decision (LOOKAHEAD steps before the edge), on the straight
    // still: the arc begins 12 steps later.
    let late = arc_start_after(77, &|step| step >= 107) - on_time;
    assert!((11..=13).contains(&late), "{late}");
    // The same level after a post passed on time disagrees with the post's
    // fix on the same straight by 9 mm: it is not taken (a wall at the
    // edge of a receiver's range flickering fakes fixes like it).
    let against_post = arc_start(&|step| step >= 107) - on_time;
    assert!((-1..=1).contains(&against_post), "{against_post}");
    // 30 steps late: it comes on the lead-in, which it lengthens.
    let later = arc_start(&|step| step >= 125) - on_time;
    assert!((29..=31).contains(&later), "{later}");
    // A flicker of it on the straight (one step) does not stop that.
    let flicker = arc_start(&|step| step == 100 || step >= 125) - on_time;
    assert_eq!(flicker, later);
    // Seen on time and lost a while to dropouts, the level seen again on
    // the lead-in is no fix.
    let again = arc_start(&|step| step >= 95 && !(100..124).contains(&step)) - on_time;
    assert_eq!(again, 0);
}

/// The walls of the first straight and the cell it enters, (0, 1): a
/// front wall (seen from step 40), the right wall ending at the post into
/// (0, 1) at step `post` (65 for a mouse on time), the left one at step
/// `left_ends`.
fn turn_walls(post: i64, left_ends: i64) -> impl Fn(i64) -> Walls {
    move |step| Walls {
        left: step < left_ends,
        front: step >= 40,
        right: step < post,
    }
}

/// The left wheel's steps when the first arc begins: the first decision,
/// entering (0, 1), reads a front wall and an open right side, a
/// continuous right turn. The receivers see `walls`, and the front's edge
/// level at the steps `edge` gives; `detect` then changes what they
/// detect in each period (from the left-motor step, the front's setting
/// and what they would detect).
fn first_arc_start(
    cfg: Config,
    walls: impl Fn(i64) -> Walls,
    edge: impl Fn(i64) -> bool,
    detect: impl Fn(i64, u8, [bool; SENSORS]) -> [bool; SENSORS],
) -> i64 {
    let tables = Tables::new(&cfg);
    let seen = |step: i64| {
        let mut c = codes(walls(step));
        if edge(step) {
            c[2] |= crate::board::FRONT_EDGE;
        }
        c
    };
    let (fw, hw) = drive_detecting(
        corridor_firmware_of(cfg, &tables),
        |_| {},
        |step, hw: &MockBoard| detect(step, hw.settings[2], hw.detect(seen(step))),
        |fw, hw| fw.current[0].is_some_and(|s| s.straight.is_none()) || hw.steps[0] > 400,
    );
    assert!(
        fw.current[0].is_some_and(|s| s.straight.is_none()),
        "no arc"
    );
    hw.steps[0]
}

#[test]
fn a_front_edge_read_lost_while_it_is_confirmed_still_fixes_the_edge_where_it_was_first_seen() {
    // A mouse 30 steps late: the front's edge level first comes on the
    // lead-in, at step 125 (see the late mouse's test), and lengthens it.
    // Its second read is lost (a dropout). Dropped at that miss, the level
    // seen again was no change (its loss had not held), and the edge went
    // unfixed; it is confirmed by the next read that sees it instead.
    let edge_from = |lose: u32| {
        let reads = core::cell::Cell::new(0u32);
        first_arc_start(
            THESIS,
            turn_walls(65, i64::MAX),
            |_| false,
            |step, setting, mut detected| {
                if step >= 125 && setting == 1 {
                    reads.set(reads.get() + 1);
                    detected[2] = reads.get() != lose;
                }
                detected
            },
        )
    };
    let seen_at_once = edge_from(0);
    assert_eq!(edge_from(2), seen_at_once);
    // The fix is timed from the first read: one lost read of it (half a
    // step at this speed) moves the arc by at most a step.
    let first_lost = edge_from(1) - seen_at_once;
    assert!((0..=1).contains(&first_lost), "{first_lost}");
}

#[test]
fn a_side_wall_changing_on_a_turns_lead_in_does_not_move_the_arc() {
    // The lead-in (here 40 mm, 51 steps) begins at the cell edge (step
    // 115), past the post the side receivers fix the edge on; what they
    // see change on it is the turn cell's wall (here the left one ends at
    // step 125, or flickers at the edge of the receiver's range), no post
    // of the edge. Taken for one, a face 39 mm ahead at the lead-in's end
    // (32 mm on) moved the arc 9 steps later.
    let cfg = Config {
        turn_straight_um: 40_000,
        ..THESIS
    };
    let no_change = first_arc_start(cfg, turn_walls(65, i64::MAX), |_| false, |_, _, d| d);
    let ends = first_arc_start(cfg, turn_walls(65, 125), |_| false, |_, _, d| d);
    assert_eq!(ends, no_change);
}

#[test]
fn the_search_slows_from_its_straights_speed_to_its_turns_speed_on_the_lead_in() {
    // The fast profile's search: straights at 400 steps/s, the thesis'
    // turn with its outer wheel at 300.
    let cfg = Config {
        search_accel: 4370,
        search_speed: 400,
        search_turn_speed: 300,
        ..THESIS
    };
    let tables = Tables::new(&cfg);
    let walls = |step| codes(turn_walls(65, i64::MAX)(step));
    // The left wheel is the right turn's outer one; its count against the
    // table's for a speed (the table's nearest entry below it).
    let at = |fw: &Firmware, steps_s| {
        let entry = tables.search.index_for(cfg.timer_hz, steps_s);
        fw.drives[0].counts_now(&tables.search) == tables.search.count(entry)
    };
    let (fw, _) = drive(
        corridor_firmware_of(cfg, &tables),
        |_| {},
        walls,
        |_, hw| hw.steps[0] >= 60,
    );
    assert!(at(&fw, 400), "the straight not at 400 steps/s");
    let in_arc = |fw: &Firmware| fw.current[0].is_some_and(|s| s.straight.is_none());
    let (fw, _) = drive(
        corridor_firmware_of(cfg, &tables),
        |_| {},
        walls,
        |fw, hw| in_arc(fw) || hw.steps[0] > 400,
    );
    assert!(in_arc(&fw), "no arc");
    assert!(at(&fw, 300), "the arc not at 300 steps/s");
}

/// The left wheel's steps where the search's stop at the centre of the
/// dead end (0, 1) ends (the pivot begins): the front receiver reports its
/// near level from step `near_from` on.
fn dead_end_stop(near_from: i64) -> i64 {
    dead_end_stop_of(THESIS, near_from).0
}

/// [`dead_end_stop`] with the constants `cfg`, and whether the pivot
/// starts from rest (the stop ended on the table's first step).
fn dead_end_stop_of(cfg: Config, near_from: i64) -> (i64, bool) {
    let tables = Tables::new(&cfg);
    let seen = |step: i64| {
        let mut c = codes(Walls {
            left: true,
            front: step >= 40,
            right: true,
        });
        if step >= near_from {
            c[2] |= crate::board::FRONT_NEAR;
        }
        c
    };
    let pivot = |fw: &Firmware| fw.current[0].is_some_and(|s| s.straight.is_none());
    let (fw, hw) = drive(
        corridor_firmware_of(cfg, &tables),
        |_| {},
        seen,
        |fw, hw| pivot(fw) || hw.steps[0] > 600,
    );
    assert!(pivot(&fw), "no pivot");
    let from_rest = fw.drives[0].counts_now(&tables.search) == tables.search.count(0);
    (hw.steps[0], from_rest)
}

/// A search in clothoids as session 24 tried it on the way to
/// `sprint-search`'s 650 / 420: straights at 700 steps/s, clothoids at
/// 450 on arcs with 40 mm straights beside them.
const FAST_SEARCH: Config = Config {
    search_accel: 4370,
    search_speed: 700,
    search_turn_speed: 450,
    turn_straight_um: 40_000,
    search_clothoid_turns: true,
    ..THESIS
};

#[test]
fn a_search_stop_from_speed_slows_first_and_comes_to_rest_where_the_near_level_puts_it() {
    // From 700 steps/s the brake takes 56 steps, more than the 39.5 the
    // near level leaves; 10 mm early it left 26. The stop slows to what
    // the near level leaves first, so that the pivot starts from rest.
    let (on_time, rest) = dead_end_stop_of(FAST_SEARCH, 190);
    assert!((228..=231).contains(&on_time), "stopped at {on_time}");
    assert!(rest, "the stop on time ended moving");
    let (early, rest) = dead_end_stop_of(FAST_SEARCH, 177);
    assert!(
        (on_time - 15..=on_time - 11).contains(&early),
        "stopped at {early}"
    );
    assert!(rest, "the stop 10 mm early ended moving");
}

/// Drives [`FAST_SEARCH`] through its first turn, a right clothoid into
/// (0, 1), until `done` holds once the arc has begun.
fn through_the_first_clothoid<'t>(
    tables: &'t Tables,
    done: impl Fn(&Firmware) -> bool,
) -> Firmware<'t> {
    let walls = |step| codes(turn_walls(65, i64::MAX)(step));
    let arc_seen = core::cell::Cell::new(false);
    let (fw, _) = drive(
        corridor_firmware_of(FAST_SEARCH, tables),
        |_| {},
        walls,
        |fw, hw| {
            arc_seen.set(arc_seen.get() || fw.current[0].is_some_and(|s| s.straight.is_none()));
            (arc_seen.get() && done(fw)) || hw.steps[0] > 800
        },
    );
    assert!(arc_seen.get(), "no arc");
    fw
}

#[test]
fn a_search_clothoids_straight_out_of_its_cell_keeps_the_turns_speed() {
    let tables = Tables::new(&FAST_SEARCH);
    let out = |fw: &Firmware| fw.current[0].is_some_and(|s| s.is(Straight::ToEdge));
    let fw = through_the_first_clothoid(&tables, out);
    let turn = tables.search.index_for(FAST_SEARCH.timer_hz, 450);
    assert!(out(&fw), "no straight out of the arc");
    assert_eq!(
        fw.current[0].unwrap().legs[0].profile,
        Profile::Ramp {
            top: turn,
            end: turn
        }
    );
}

#[test]
fn after_a_search_clothoid_the_front_wall_is_voted_from_the_arcs_end_on() {
    // As the straight out begins, the front's vote already holds the
    // readings of the arc's last 25 steps; the side receivers', which
    // look across the turn there, start with the straight.
    let tables = Tables::new(&FAST_SEARCH);
    let fw = through_the_first_clothoid(&tables, |fw| {
        fw.current[0].is_some_and(|s| s.is(Straight::ToEdge))
    });
    assert!(fw.samples[1] >= 16, "front readings {}", fw.samples[1]);
    assert!(fw.samples[0] <= 4, "side readings {}", fw.samples[0]);
}

#[test]
fn the_front_walls_near_level_moves_the_stop_by_at_most_40_mm() {
    // The centre of (0, 1) is 229 steps out; the near level (60 mm) comes
    // on 31 mm (39.5 steps) before it.
    let on_time = dead_end_stop(190);
    assert!((228..=231).contains(&on_time), "stopped at {on_time}");
    // 10 mm early: the stop moves with it.
    let early = dead_end_stop(177);
    assert!(
        (on_time - 15..=on_time - 11).contains(&early),
        "stopped at {early}"
    );
    // 25 mm early (32 steps; a post's fix may move an edge by 15 mm): so
    // does it.
    let far_off = dead_end_stop(158);
    assert!(
        (on_time - 34..=on_time - 30).contains(&far_off),
        "stopped at {far_off}"
    );
    // A receiver stuck on reads it at once, 59 mm early: ignored, the
    // stop is where the odometer puts it (taken, it stopped the mouse
    // 59 mm short, lost).
    let stuck = dead_end_stop(0);
    assert!((228..=231).contains(&stuck), "stopped at {stuck}");
}

#[test]
fn in_a_fast_run_the_receivers_turn_the_mouse_by_at_most_three_degrees_on_a_straight() {
    // The fast run's table from the first straight on.
    let cfg = FAST_AT_SEARCH_SPEEDS;
    let tables = Tables::new(&cfg);
    // Far from the left wall all the way (the right side open after the
    // start): each straight steers left, a step in every gap of 12 while
    // it cruises, until the corrections have turned the mouse by
    // STEER_MOST steps: the first straight (to step 115) and the second
    // cell's (to 344) by 10 at step 330. The search, which has no such
    // limit, takes 17 on the second alone.
    let seen = |step: i64| {
        let right = if step < 10 { SIDE_NEAR } else { SIDE_NONE };
        [SIDE_FAR, 0, 0, 0, right]
    };
    let steered_by = |fast: bool, step: i64| {
        let fw = corridor_firmware_of(cfg, &tables);
        let set_off = |fw: &mut Firmware| fw.fast_table = fast;
        let (_, hw) = drive(fw, set_off, seen, |_, hw| {
            between_steps(hw) && hw.steps[0] >= step
        });
        hw.steps[1] - hw.steps[0]
    };
    assert_eq!(steered_by(true, 330), 2 * STEER_MOST as i64);
    assert_eq!(steered_by(true, 340), 2 * STEER_MOST as i64);
    // So with corrections on the ramp, which may come while one motor has
    // begun the next straight and the other not: they wait until both
    // have (counted against the straight being left, and its count then
    // cleared, a sixth made it 11).
    let ramps = Config {
        fast_ramp_corrections: true,
        ..cfg
    };
    let ramp_tables = Tables::new(&ramps);
    let fw = corridor_firmware_of(ramps, &ramp_tables);
    let set_off = |fw: &mut Firmware| fw.fast_table = true;
    let (_, hw) = drive(fw, set_off, seen, |_, hw| {
        between_steps(hw) && hw.steps[0] >= 330
    });
    assert_eq!(hw.steps[1] - hw.steps[0], 2 * STEER_MOST as i64);
    // A lag shows in the steps 8 intervals after it is asked for: the
    // first straight's last shows by step 125.
    let second = steered_by(false, 330) - steered_by(false, 125);
    assert!(second > 2 * STEER_MOST as i64, "{second}");
}

#[test]
fn corrections_come_no_closer_than_the_posture_gaps_time() {
    // The straight above, far from the left wall, the fast run at
    // 200 steps/s: 12 steps (the step gap) are 60 ms there. A time gap of
    // 120 ms (24 steps at that speed) halves the corrections made by
    // step 80 (where the step gap's reach the first straight's
    // `STEER_MOST`).
    let steered_by = |cfg: Config, step: i64| {
        let tables = Tables::new(&cfg);
        let seen = |s: i64| {
            let right = if s < 10 { SIDE_NEAR } else { SIDE_NONE };
            [SIDE_FAR, 0, 0, 0, right]
        };
        let fw = corridor_firmware_of(cfg, &tables);
        let set_off = |fw: &mut Firmware| fw.fast_table = true;
        let (_, hw) = drive(fw, set_off, seen, |_, hw| {
            between_steps(hw) && hw.steps[0] >= step
        });
        hw.steps[1] - hw.steps[0]
    };
    let timed = Config {
        posture_gap_us: 120_000,
        ..FAST_AT_SEARCH_SPEEDS
    };
    let (steps, fewer) = (steered_by(FAST_AT_SEARCH_SPEEDS, 80), steered_by(timed, 80));
    // 5 against 3: the first comes at the same step, and every next one
    // 24 steps after the one before, not 12.
    assert!(
        steps >= 5 && 2 * fewer <= steps + 2,
        "{steps} against {fewer}"
    );
}

/// The receivers of a mouse far from the left wall (the right side open
/// after the start) from step 10 to 150, then reading `back` on the left.
fn out_and_back(back: u8) -> impl Fn(i64) -> [u8; SENSORS] {
    move |step| {
        let right = if step < 10 { SIDE_NEAR } else { SIDE_NONE };
        let left = match step {
            ..10 => SIDE_NEAR,
            10..150 => SIDE_FAR,
            _ => back,
        };
        [left, 0, 0, 0, right]
    }
}

#[test]
fn back_on_its_line_the_mouse_turns_back_what_its_corrections_turned_it_by_beyond_their_mean() {
    // Far from the left wall (the right side open after the start) from
    // step 10 to 150, on its line from then on. The corrections (one in
    // each gap of 12 steps while the legs cruise, from step 20) have
    // turned the mouse by 10 steps at step 150, and by 5 on average over
    // the steps since they began: it has come back as far as it went out,
    // so it pointed 5 steps right when it left its line and points 5 left
    // now. Back on its line it turns back those 5, where the thesis' rule
    // keeps them and carries it on across. A wall that ends instead says
    // nothing of the line: the heading is kept, with one correction more
    // (the search reads its receivers steady, so "too far" outlasts the
    // wall by two reads of its far level).
    let tables = Tables::new(&THESIS);
    let steered_at = |back: u8, step: i64| {
        let (_, hw) = drive_seeing(&tables, out_and_back(back), |_, hw| {
            between_steps(hw) && hw.steps[0] >= step
        });
        hw.steps[1] - hw.steps[0]
    };
    assert_eq!(steered_at(SIDE_NEAR, 150), 10);
    assert_eq!(steered_at(SIDE_NEAR, 330), 5);
    assert_eq!(steered_at(SIDE_NONE, 330), 11);
}

#[test]
fn no_run_is_steered_off_its_line_by_near_bursts_lost_in_pairs() {
    // Centred in a corridor, the left receiver loses `lost` near bursts in
    // a row (twice as many periods) in every eight: two read as they come
    // are "too far from the left wall" for four periods, past the
    // debounce.
    let cfg = FAST_AT_SEARCH_SPEEDS;
    let tables = Tables::new(&cfg);
    let steered = |fast: bool, lost: u32| {
        let periods = core::cell::Cell::new(0u32);
        let seen = |_| {
            let n = periods.get();
            periods.set(n + 1);
            let mut c = codes(CORRIDOR);
            if n % 16 < 2 * lost {
                c[0] = SIDE_FAR;
            }
            c
        };
        let set_off = |fw: &mut Firmware| fw.fast_table = fast;
        let (_, hw) = drive(
            corridor_firmware_of(cfg, &tables),
            set_off,
            seen,
            |_, hw| between_steps(hw) && hw.steps[0] >= 330,
        );
        hw.steps[1] - hw.steps[0]
    };
    // Both runs read them steady: a level counts while either of its last
    // two reads saw it.
    assert_eq!(steered(false, 2), 0);
    assert_eq!(steered(true, 2), 0);
    // Four lost in a row read "too far" even so, and steer the mouse left.
    assert!(steered(true, 4) > 0);
    assert!(steered(false, 4) > 0);
}

#[test]
fn a_fast_run_reads_the_front_edge_level_nearer_the_edge() {
    // The front alternates its wall level with an edge level: the search
    // the one 16 mm before the edge (its turns' 25 mm straights), a fast
    // run the one 8 mm before it (its clothoids' shorter ones).
    let cfg = FAST_AT_SEARCH_SPEEDS;
    let tables = Tables::new(&cfg);
    let asked = |fast: bool| {
        let front = core::cell::Cell::new(0u8);
        let set_off = |fw: &mut Firmware| fw.fast_table = fast;
        drive_detecting(
            corridor_firmware_of(cfg, &tables),
            set_off,
            |step, hw| {
                if step > 0 {
                    front.set(front.get() | 1 << hw.settings[2]);
                }
                hw.detect(codes(CORRIDOR))
            },
            |_, hw| between_steps(hw) && hw.steps[0] >= 100,
        );
        front.get()
    };
    assert_eq!(asked(false), 1 << 0 | 1 << 1);
    assert_eq!(asked(true), 1 << 0 | 1 << 2);
}

#[test]
fn a_fast_run_too_turns_back_what_its_corrections_turned_it_by_beyond_their_mean() {
    // As the search does (`back_on_its_line_the_mouse_turns_back_…`),
    // with the fast run's table at search speeds: far from the left wall
    // from step 10 to 150, then on its line. Back on it, the mouse turns
    // back the corrections' excess over their mean; a wall that ends
    // instead keeps the heading.
    let cfg = FAST_AT_SEARCH_SPEEDS;
    let tables = Tables::new(&cfg);
    let steered_at = |back: u8, step: i64| {
        let set_off = |fw: &mut Firmware| fw.fast_table = true;
        let (_, hw) = drive(
            corridor_firmware_of(cfg, &tables),
            set_off,
            out_and_back(back),
            |_, hw| between_steps(hw) && hw.steps[0] >= step,
        );
        hw.steps[1] - hw.steps[0]
    };
    // 9 corrections out (the first straight's held at `STEER_MOST` from
    // step 80 to its end at 115), 4 on average: 5 turned back (without
    // the turn back, as before session 16, a fast run kept all 9, as it
    // does when the wall ends).
    assert_eq!(steered_at(SIDE_NEAR, 160), 9);
    assert_eq!(steered_at(SIDE_NEAR, 330), 4);
    assert_eq!(steered_at(SIDE_NONE, 330), 9);
}

/// Fast runs in clothoids at 500 steps/s, a staircase's at 480, on the
/// grip margin's acceleration, straights to 1000 steps/s.
const CLOTHOID_RUNS: Config = Config {
    fast_accel: 4370,
    fast_top_speed: 1000,
    fast_sprint_speed: 1000,
    fast_turn_speed: 500,
    fast_stair_turn_speed: 480,
    fast_clothoid_turns: true,
    yaw_half_period_us: 46_200,
    ..THESIS
};

/// A firmware with the constants `cfg` in a fast run, at a cell edge
/// after three cells of straight.
fn in_a_fast_run(cfg: Config, tables: &Tables) -> Firmware<'_> {
    let mut fw = corridor_firmware_of(cfg, tables);
    fw.state = RunState::FastRun;
    fw.fast_table = true;
    fw.place = Place::Edge;
    fw.last_cells = 3;
    fw
}

#[test]
fn a_fast_runs_staircase_turns_at_its_staircase_speed_and_its_other_turns_at_its_turn_speed() {
    // A right turn with three cells before and after it, then a left one
    // with one cell after it (the next turn follows at once).
    let cfg = CLOTHOID_RUNS;
    let tables = Tables::new(&cfg);
    let mut fw = in_a_fast_run(cfg, &tables);
    let turn = tables.fast.index_for(cfg.timer_hz, 500);
    let stair = tables.fast.index_for(cfg.timer_hz, 480);
    assert!(stair < turn);
    let (right, left, last) = (
        Move {
            turn: Rel::Right,
            cells: 3,
        },
        Move {
            turn: Rel::Left,
            cells: 1,
        },
        Move {
            turn: Rel::Right,
            cells: 2,
        },
    );
    // Each move's lead-in speed and the speed its straight ends at.
    let mut speeds = |mv: Move, next: Option<Move>| {
        fw.next_move = next;
        fw.queue_move(mv, fw.end_after(next));
        fw.queue.release();
        let mut ramps = [None; 2];
        while let Some(seg) = fw.queue.take(0) {
            fw.queue.take(1);
            if let Profile::Ramp { top, end } = seg.legs[0].profile {
                match seg.straight {
                    Some(Straight::LeadIn | Straight::Plain) => ramps[0] = Some(top),
                    _ => ramps[1] = Some(end),
                }
            }
        }
        ramps
    };
    // Three cells on both sides: the turn speed; the straight after it
    // slows to the staircase's.
    assert_eq!(speeds(right, Some(left)), [Some(turn), Some(stair)]);
    // The turn one cell before the next: the staircase's speed, as is the
    // one after it (one cell before it).
    assert_eq!(speeds(left, Some(last)), [Some(stair), Some(stair)]);
    assert_eq!(speeds(last, None), [Some(stair), Some(0)]);
}

/// The top index and the steps of the straight `fw` queues after a right
/// turn with `cells` cells after it (the arc takes most of the first),
/// ending at the next turn's index `turn`.
fn straight_after_a_turn(fw: &mut Firmware, cells: u8, turn: u16) -> (u16, u32) {
    let next = Some(Move {
        turn: Rel::Left,
        cells: 3,
    });
    fw.next_move = next;
    fw.queue_move(
        Move {
            turn: Rel::Right,
            cells,
        },
        fw.end_after(next),
    );
    fw.queue.release();
    let mut out = None;
    while let Some(seg) = fw.queue.take(0) {
        fw.queue.take(1);
        if let (true, Profile::Ramp { top, end }) = (seg.is(Straight::ToEdge), seg.legs[0].profile)
        {
            assert_eq!(end, turn);
            out = Some((top, seg.legs[0].steps));
        }
    }
    out.expect("a straight to the next turn")
}

#[test]
fn a_fast_straight_goes_past_the_top_speed_only_as_far_as_a_cell_of_cruise_is_left() {
    // Straights top out at 1000 steps/s and sprint to 1400; each is
    // entered out of a clothoid at 500 steps/s and ends at the next one's.
    let cfg = Config {
        fast_sprint_speed: 1400,
        fast_stair_turn_speed: 500,
        ..CLOTHOID_RUNS
    };
    let tables = Tables::new(&cfg);
    let mut fw = in_a_fast_run(cfg, &tables);
    let index = |speed| tables.fast.index_for(cfg.timer_hz, speed);
    let (top, sprint, turn) = (index(1000), index(1400), index(500));
    let cell = fw.steps(cfg.cell_mm as u64 * 1000);
    let mut straight = |cells| straight_after_a_turn(&mut fw, cells, turn);
    // A cell of straight: no room for more than the top speed.
    assert_eq!(straight(2).0, top);
    // Eight: the sprint speed.
    assert_eq!(straight(9).0, sprint);
    // Two: faster than the top speed, as far as a cell of cruise is left
    // (up from the turn's index and down to it, one index a step).
    let (two, steps) = straight(3);
    assert!(top < two && two < sprint, "{two}");
    let cruise = steps - 2 * (two - turn) as u32;
    assert!(cruise >= cell && cruise < cell + 3, "{cruise} of {cell}");
}

#[test]
fn with_corrections_on_the_ramp_a_fast_straight_sprints_as_far_as_it_can_ramp_up_and_down() {
    // As above, the posture correcting on the ramps too: no cruise is kept.
    let cfg = Config {
        fast_sprint_speed: 1400,
        fast_stair_turn_speed: 500,
        fast_ramp_corrections: true,
        ..CLOTHOID_RUNS
    };
    let tables = Tables::new(&cfg);
    let mut fw = in_a_fast_run(cfg, &tables);
    let index = |speed| tables.fast.index_for(cfg.timer_hz, speed);
    let (top, sprint, turn) = (index(1000), index(1400), index(500));
    let mut straight = |cells| straight_after_a_turn(&mut fw, cells, turn);
    // Two cells: already the sprint speed (with a cell of cruise, between
    // the top speed and it).
    assert_eq!(straight(3).0, sprint);
    // One: as fast as it can go up from the turn's index and down to it
    // again, one index a step (with a cell of cruise: the top speed).
    let (peak, steps) = straight(2);
    assert!(top < peak && peak < sprint, "{peak}");
    let ramps = 2 * (peak - turn) as u32;
    assert!(
        ramps <= steps && steps < ramps + 3,
        "{steps} steps, {ramps} on the ramps"
    );
}

#[test]
fn a_diagonal_that_reads_close_for_a_cell_and_a_half_is_no_longer_believed() {
    // In a corridor with both side walls near, a left diagonal stuck on
    // "close" is believed: the mouse is steered right at every gap (the
    // mock's walls do not move with it). After a cell and a half of
    // straight (344 steps) it is found stuck and steers it no more.
    let tables = Tables::new(&THESIS);
    let steered_at = |close: core::ops::Range<i64>, step: i64| {
        let seen = |s: i64| {
            let mut c = codes(CORRIDOR);
            if close.contains(&s) {
                c[1] |= crate::board::DIAG_CLOSE;
            }
            c
        };
        let (_, hw) = drive_seeing(&tables, seen, |_, hw| {
            between_steps(hw) && hw.steps[0] >= step
        });
        hw.steps[0] - hw.steps[1]
    };
    let stuck = |step| steered_at(0..i64::MAX, step);
    // Believed over the first 300 steps.
    assert!(stuck(300) >= 20, "{}", stuck(300));
    assert!(stuck(300) > stuck(200) && stuck(200) > stuck(100));
    // Then never again (the heading owed turns some of it back).
    assert!(stuck(600) <= stuck(400) && stuck(400) <= stuck(300));
}

#[test]
fn a_diagonal_that_reads_close_while_its_side_reads_its_wall_far_is_no_longer_believed() {
    // A left diagonal stuck on "close" from the start, in a corridor whose
    // left wall reads far over the first 40 steps (the mouse 8 mm right
    // of its line, which a close diagonal says it cannot be) and near
    // after. Found stuck over those 40 steps, it does not steer the mouse
    // right once the wall reads near; with the side receivers missing a
    // fifth of their walls (so a far read may be a near level lost) it is
    // believed until the cell and a half of straight.
    let tables = Tables::new(&THESIS);
    let steered = |missed: u16, step: i64| {
        let seen = |s: i64| {
            let mut c = codes(CORRIDOR);
            if s < 40 {
                c[0] = crate::board::SIDE_FAR;
            }
            c[1] |= crate::board::DIAG_CLOSE;
            c
        };
        let fw = corridor_firmware(&tables);
        let (_, hw) = drive(
            fw,
            |fw| fw.wall_reads = (2000, missed),
            seen,
            |_, hw| between_steps(hw) && hw.steps[0] >= step,
        );
        hw.steps[0] - hw.steps[1]
    };
    // Healthy side receivers: steered no more after the far stretch (its
    // own corrections to the left, toward the wall read far, at most).
    assert!(steered(0, 300) <= steered(0, 40), "{}", steered(0, 300));
    // Dropping out: believed, steered right well past it.
    assert!(
        steered(400, 300) >= steered(400, 40) + 10,
        "{}",
        steered(400, 300)
    );
}

#[test]
fn the_fast_runs_are_guarded_once_the_side_receivers_miss_more_of_their_walls_than_the_profile_allows()
 {
    let cfg = Config {
        fast_sprint_speed: 1950,
        fast_ramp_corrections: true,
        posture_gap_us: 12_000,
        dropout_guard_permille: 50,
        guarded_sprint_speed: 1400,
        ..THESIS
    };
    let tables = Tables::new(&cfg);
    let f = cfg.timer_hz;
    // The vote at rest in the corridor, the left receiver's far level
    // missing the wall in `dropped` of its 32 readings: counted as read.
    for dropped in [0, 2, 8] {
        let mut fw = corridor_firmware_of(cfg, &tables);
        let mut hw = MockBoard::new(f);
        start_dropping_left(&mut fw, &mut hw, dropped);
        fw.count_misses(fw.read_walls());
        let r = fw.receivers();
        assert_eq!((r.reads, r.missed), (64, dropped), "{dropped} dropped");
    }
    // Judged at the fast run's start: 5 % of 2000 readings missed is
    // within the guard, 5.05 % is not; fewer than GUARD_READS readings
    // are not judged.
    for (reads, missed, guarded) in [(2000, 100, false), (2000, 101, true), (999, 500, false)] {
        let mut fw = corridor_firmware_of(cfg, &tables);
        fw.wall_reads = (reads, missed);
        fw.guard_against_dropouts();
        assert_eq!(fw.receivers().guarded, guarded, "{missed} of {reads}");
        let sprint = if guarded { 1400 } else { 1950 };
        assert_eq!(fw.idx.fast_sprint, tables.fast.index_for(f, sprint));
        assert_eq!(fw.cfg.fast_ramp_corrections, !guarded);
        assert_eq!(fw.cfg.posture_gap_us, if guarded { 0 } else { 12_000 });
    }
    // A guard with no speed to fall back to is not a build.
    let no_speed = Config {
        guarded_sprint_speed: 0,
        ..cfg
    };
    assert!(matches!(
        Firmware::new(no_speed, &tables, &corridor_search()),
        Err(FirmwareError::Geometry)
    ));
}

/// The `race` profile's search: straights sprinting toward 1000 steps/s
/// between edges, lone turns at 500 steps/s on the 60 mm arc, staircase
/// turns at 420 on the 50 mm arc, the search guarded at 5 %.
const SPRINTING_SEARCH: Config = Config {
    search_accel: 4370,
    search_speed: 650,
    search_sprint_speed: 1000,
    search_turn_speed: 500,
    turn_straight_um: 30_000,
    search_stair_turn_speed: 420,
    search_stair_turn_straight_um: 40_000,
    search_clothoid_turns: true,
    dropout_guard_permille: 50,
    guarded_sprint_speed: 1000,
    ..THESIS
};

/// A search firmware with the constants `cfg` at a cell edge, the move
/// queued last a straight (`after_turn` false) or a continuous turn.
fn at_a_search_edge(cfg: Config, tables: &Tables, after_turn: bool) -> Firmware<'_> {
    let mut fw = corridor_firmware_of(cfg, tables);
    fw.state = RunState::Search;
    fw.place = Place::Edge;
    fw.last_cells = if after_turn { 0 } else { 1 };
    fw
}

/// The segments a search move queues from a cell edge, each as its
/// straight's kind (`None`: an arc), and its left wheel's steps and
/// profile.
fn search_move_segments(
    fw: &mut Firmware,
    turn: Rel,
) -> std::vec::Vec<(Option<Straight>, u32, Profile)> {
    fw.queue_move(Move { turn, cells: 1 }, End::Cruise);
    fw.queue.release();
    let mut segs = std::vec::Vec::new();
    while let Some(seg) = fw.queue.take(0) {
        fw.queue.take(1);
        segs.push((seg.straight, seg.legs[0].steps, seg.legs[0].profile));
    }
    segs
}

#[test]
fn a_sprinting_searchs_straight_ramps_toward_its_sprint_and_ends_at_the_turn_speed() {
    let tables = Tables::new(&SPRINTING_SEARCH);
    let f = SPRINTING_SEARCH.timer_hz;
    let (sprint, turn) = (
        tables.search.index_for(f, 1000),
        tables.search.index_for(f, 500),
    );
    let mut fw = at_a_search_edge(SPRINTING_SEARCH, &tables, false);
    let segs = search_move_segments(&mut fw, Rel::Front);
    assert_eq!(segs.len(), 1);
    assert!(segs[0].0 == Some(Straight::ToEdge));
    assert_eq!(
        segs[0].2,
        Profile::Ramp {
            top: sprint,
            end: turn
        }
    );
    // Without the sprint the same straight cruises at the search speed.
    let cruising = Config {
        search_sprint_speed: 0,
        ..SPRINTING_SEARCH
    };
    let tables = Tables::new(&cruising);
    let mut fw = at_a_search_edge(cruising, &tables, false);
    let top = tables.search.index_for(f, 650);
    let segs = search_move_segments(&mut fw, Rel::Front);
    assert_eq!(segs[0].2, Profile::Ramp { top, end: top });
}

#[test]
fn a_sprinting_searchs_straight_passes_its_cruise_speed_halfway_along_the_cell() {
    // Down the corridor: halfway through the second cell (the first
    // decision at 115 steps, the cell 229 more) the wheels are past the
    // 650 steps/s the search would cruise at, and slow again at its end.
    let tables = Tables::new(&SPRINTING_SEARCH);
    let cruise = tables
        .search
        .count(tables.search.index_for(SPRINTING_SEARCH.timer_hz, 650));
    let walls = |_| codes(CORRIDOR);
    let (fw, _) = drive(
        corridor_firmware_of(SPRINTING_SEARCH, &tables),
        |_| {},
        walls,
        |_, hw| hw.steps[0] >= 115 + 114,
    );
    let mid = fw.drives[0].counts_now(&tables.search);
    assert!(
        mid < cruise,
        "{mid} counts a step at mid-cell, {cruise} at 650 steps/s"
    );
    let (fw, _) = drive(
        corridor_firmware_of(SPRINTING_SEARCH, &tables),
        |_| {},
        walls,
        |_, hw| hw.steps[0] >= 115 + 226,
    );
    let end = fw.drives[0].counts_now(&tables.search);
    assert!(end > cruise, "{end} counts a step at the cell's end");
}

#[test]
fn a_search_turn_right_after_a_turn_takes_the_staircase_arc_and_speed() {
    let tables = Tables::new(&SPRINTING_SEARCH);
    let f = SPRINTING_SEARCH.timer_hz;
    let (turn, stair) = (
        tables.search.index_for(f, 500),
        tables.search.index_for(f, 420),
    );
    // The lead-in before the arc: its speed and length.
    let lead_in = |after_turn| {
        let mut fw = at_a_search_edge(SPRINTING_SEARCH, &tables, after_turn);
        let segs = search_move_segments(&mut fw, Rel::Right);
        assert_eq!(segs.len(), 3, "lead-in, arc, straight out");
        assert!(segs[1].0.is_none());
        (segs[0].2, segs[0].1, fw.last_cells)
    };
    let (lone, lone_steps, after_lone) = lead_in(false);
    let (staircase, stair_steps, after_stair) = lead_in(true);
    assert_eq!(
        lone,
        Profile::Ramp {
            top: turn,
            end: turn
        }
    );
    assert_eq!(
        staircase,
        Profile::Ramp {
            top: stair,
            end: stair
        }
    );
    // 40 mm of straight beside the 50 mm arc, 30 beside the 60 mm one,
    // each less its clothoid's shortening: about 13 mm longer.
    assert!(
        (14..=20).contains(&(stair_steps - lone_steps)),
        "{stair_steps} against {lone_steps}"
    );
    // Either way the next turn comes right after a turn.
    assert_eq!((after_lone, after_stair), (0, 0));
}

#[test]
fn the_search_stops_sprinting_once_its_side_receivers_miss_more_than_the_guard_allows() {
    let tables = Tables::new(&SPRINTING_SEARCH);
    let f = SPRINTING_SEARCH.timer_hz;
    let stair = tables.search.index_for(f, 420);
    // 5 % of 64 readings missed is within the guard, 5.05 % is not; fewer
    // than SEARCH_GUARD_READS readings are not judged.
    for (reads, missed, guarded) in [(64, 3, false), (64, 4, true), (63, 40, false)] {
        let mut fw = at_a_search_edge(SPRINTING_SEARCH, &tables, false);
        fw.wall_reads = (reads, missed);
        fw.guard_search_against_dropouts();
        assert_eq!(
            fw.cfg.search_sprint_speed == 0,
            guarded,
            "{missed} of {reads}"
        );
        // Guarded, every turn is a staircase's.
        let segs = search_move_segments(&mut fw, Rel::Right);
        let lead_in_top = match segs[0].2 {
            Profile::Ramp { top, .. } => top,
            p => panic!("{p:?}"),
        };
        assert_eq!(lead_in_top == stair, guarded, "{missed} of {reads}");
        // The fast runs are judged on their own, at their start.
        assert!(!fw.receivers().guarded);
    }
}

#[test]
fn a_turn_with_straight_cells_after_it_leaves_no_staircase_for_the_next() {
    // On the way home a move is a turn and the cells after it: the next
    // turn has those cells (less the turn's own) of straight before it.
    let tables = Tables::new(&SPRINTING_SEARCH);
    let mut fw = at_a_search_edge(SPRINTING_SEARCH, &tables, false);
    fw.state = RunState::Returning;
    fw.queue_move(
        Move {
            turn: Rel::Right,
            cells: 3,
        },
        End::Cruise,
    );
    assert_eq!(fw.last_cells, 2);
    let turn = tables.search.index_for(SPRINTING_SEARCH.timer_hz, 500);
    fw.queue.clear();
    let segs = search_move_segments(&mut fw, Rel::Left);
    assert_eq!(
        segs[0].2,
        Profile::Ramp {
            top: turn,
            end: turn
        }
    );
}
