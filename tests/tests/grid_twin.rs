//! The grid twin and the firmware brain on small mazes whose counts can be
//! worked out by hand.

use firmware_core::{Brain, Cell, Decision, Dir, Outcome, Phase, Strategy};
use mousetwin::grid;
use mousetwin::mazefile::{self, Format, MazeFile};

fn maze(text: &str) -> MazeFile {
    mazefile::parse(text, "hand.txt", Format::Mazefiles).unwrap()
}

const U_TURN: &str = "\
o---o---o---o
| G         |
o---o---o   o
| S         |
o---o---o---o
";

#[test]
fn counts_on_a_u_shaped_maze_match_the_hand_count() {
    let m = maze(U_TURN);
    let r = grid::run(&m, Strategy::Optimal, &grid::Settings::builtin()).unwrap();
    assert_eq!(r.outcome, Outcome::Solved);
    assert_eq!(r.cells_to_goal, Some(5));
    // Out 5 cells with 2 turns, back 5 cells with a half turn (2) and 2
    // turns, and a half turn (2) in the start cell to face out, as the
    // firmware does before a fast run.
    assert_eq!(r.search_cells, 10);
    assert_eq!(r.search_turns, 8);
    let fast = r.timed.as_ref().unwrap();
    assert_eq!((fast.cells, fast.turns), (5, 2), "facing out: two turns");
    assert_eq!(fast.effective, 5.0);
    // mms: best run (2 turns + 5) + 0.1 × (10 turns + 15 cells).
    assert!((r.score - 9.5).abs() < 1e-9, "{}", r.score);
    assert_eq!(r.true_shortest, Some(5));
    assert!(r.is_shortest);
    assert_eq!(r.trajectory.first(), Some(&Cell::new(0, 0)));
    assert_eq!(r.trajectory.last(), Some(&Cell::new(0, 0)));
}

#[test]
fn effective_distance_follows_the_mms_rule() {
    assert_eq!(grid::effective(1), 1.0);
    assert_eq!(grid::effective(2), 2.0);
    assert_eq!(grid::effective(5), 3.5);
}

const WALLED_GOAL: &str = "\
o---o---o---o---o
|               |
o   o---o---o   o
|   | G   G |   |
o   o   o   o   o
|   | G   G |   |
o   o---o---o   o
| S |           |
o---o---o---o---o
";

#[test]
fn a_walled_off_goal_is_reported_as_no_path_by_every_strategy_back_at_the_start() {
    let m = maze(WALLED_GOAL);
    assert_eq!(grid::true_shortest(&m), None);
    for s in Strategy::ALL {
        let r = grid::run(&m, s, &grid::Settings::builtin()).unwrap();
        assert_eq!(r.outcome, Outcome::NoPath, "{}", s.name());
        assert_eq!(r.cells_to_goal, None);
        assert_eq!(r.trajectory.last(), Some(&m.start), "{}", s.name());
        assert_eq!(r.score, 2000.0, "mms: no goal, no score");
        assert!(r.fewest.is_none());
    }
}

const DEAD_END: &str = "\
o---o---o---o---o
|           | G |
o   o---o   o   o
|   |           |
o   o   o---o   o
|   |   |       |
o   o   o   o---o
| S |   |       |
o---o---o---o---o
";

/// Drives a brain through a maze with perfect sensing until it finishes.
fn drive(m: &MazeFile, strategy: Strategy) -> Brain {
    let mut brain = Brain::new(&m.search_config(strategy, u8::MAX)).unwrap();
    let (mut pos, mut heading) = (m.start, m.start_heading());
    for _ in 0..10_000 {
        brain.sense(grid::sense(m, pos, heading));
        match brain.decide() {
            Decision::Finished(_) => return brain,
            Decision::Go(mv) => {
                heading = heading.turn(mv.turn);
                pos = m.maze.neighbour(pos, heading).unwrap();
                assert!(
                    m.maze
                        .is_open(m.maze.neighbour(pos, heading.opposite()).unwrap(), heading)
                );
                assert_eq!((brain.position(), brain.heading()), (pos, heading));
            }
        }
    }
    panic!("no end");
}

#[test]
fn dead_end_corridors_are_marked_but_never_the_start_or_goal() {
    let m = maze(DEAD_END);
    let brain = drive(&m, Strategy::Dfs);
    assert_eq!(brain.phase(), Phase::Done);
    // The corridor (1,2) → (1,1) → (1,0) ends in a dead end at (1,0).
    for c in [Cell::new(1, 0), Cell::new(1, 1), Cell::new(1, 2)] {
        assert!(
            brain.dead().contains(c),
            "{c:?} is in the dead-end corridor"
        );
    }
    assert!(!brain.dead().contains(m.start));
    assert!(m.goals.iter().all(|g| !brain.dead().contains(g)));
    // The branch cell the corridor leaves, (2, 2) with three open sides,
    // is never marked.
    let branch = Cell::new(2, 2);
    assert_eq!(m.maze.open_sides(branch), 3);
    assert!(brain.maze().is_fully_known(branch));
    assert!(!brain.dead().contains(branch));
}

const LOOP: &str = "\
o---o---o---o---o
|       |     G |
o   o   o   o---o
|       |       |
o   o---o   o   o
|               |
o   o---o---o   o
| S |           |
o---o---o---o---o
";

#[test]
fn a_closed_loop_without_the_goal_is_marked_dead_once_explored() {
    let m = maze(LOOP);
    let brain = drive(&m, Strategy::Dfs);
    // The 2 × 2 block of cells (0..=1, 2..=3) is a loop hanging off (0, 1);
    // DFS goes straight into it, closes it at (1, 2) and marks it.
    let marked = [
        Cell::new(0, 2),
        Cell::new(0, 3),
        Cell::new(1, 3),
        Cell::new(1, 2),
    ]
    .iter()
    .filter(|&&c| brain.dead().contains(c))
    .count();
    assert!(marked >= 3, "loop cells marked: {marked}");
    assert!(m.goals.iter().all(|g| !brain.dead().contains(g)));
}

#[test]
fn every_strategy_enters_a_goal_cell_whose_walls_are_already_known() {
    let m = maze(DEAD_END);
    for s in Strategy::ALL {
        let r = grid::run(&m, s, &grid::Settings::builtin()).unwrap();
        assert_eq!(r.outcome, Outcome::Solved, "{}", s.name());
        let path = &r.timed.as_ref().unwrap().path;
        assert!(m.goals.contains(*path.last().unwrap()));
        assert_eq!(path.first(), Some(&m.start));
    }
}

#[test]
fn dfs_prefers_straight_on_at_a_fork() {
    // From the start, north and east are both open at (0, 1): DFS goes on north.
    let text = "\
o---o---o---o
|         G |
o   o   o   o
|           |
o   o---o---o
| S |       |
o---o---o---o
";
    let m = maze(text);
    let r = grid::run(&m, Strategy::Dfs, &grid::Settings::builtin()).unwrap();
    assert_eq!(
        &r.trajectory[..3],
        &[Cell::new(0, 0), Cell::new(0, 1), Cell::new(0, 2)]
    );
    let start = Brain::new(&m.search_config(Strategy::Dfs, u8::MAX)).unwrap();
    assert_eq!(start.heading(), Dir::North);
}

#[test]
fn the_same_maze_and_strategy_give_the_same_run() {
    let m = maze(DEAD_END);
    let a = grid::run(&m, Strategy::FloodCentripetal, &grid::Settings::builtin()).unwrap();
    let b = grid::run(&m, Strategy::FloodCentripetal, &grid::Settings::builtin()).unwrap();
    assert_eq!(a.trajectory, b.trajectory);
}

#[test]
fn a_maze_with_unknown_walls_is_refused_with_a_clear_error() {
    let text = "+---+---+\n|   .   |\n+   +---+\n| S |   |\n+---+---+\n";
    let m = mazefile::parse(text, "u.maze", Format::Kerikun).unwrap();
    let e = grid::run(&m, Strategy::Optimal, &grid::Settings::builtin())
        .unwrap_err()
        .to_string();
    assert!(e.contains("u.maze") && e.contains("unknown walls"), "{e}");
}

#[test]
fn the_search_stops_at_the_trip_cap_as_the_firmware_does() {
    // flood-frl searches back and out again until its path is proven: on
    // this generated maze (seed 7, 40 loops) that takes three trips.
    let m = mousetwin::maze::generate::generate(16, 16, 7, 40).unwrap();
    let run = |trips| {
        let settings = grid::Settings {
            trips,
            ..grid::Settings::builtin()
        };
        grid::run(&m, Strategy::FloodFrl, &settings).unwrap()
    };
    let starts = |r: &grid::GridReport| r.trajectory.iter().filter(|&&c| c == m.start).count();
    let free = run(u8::MAX);
    assert_eq!(starts(&free), 4, "three trips out and back");
    for trips in 1..=2 {
        let capped = run(trips);
        assert_eq!(capped.outcome, Outcome::Solved);
        // Leaves the start and comes back once per trip.
        assert_eq!(starts(&capped), trips as usize + 1, "{trips} trips");
        assert!(capped.search_cells < free.search_cells);
    }
}
