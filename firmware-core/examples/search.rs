//! The firmware on the mock board, through a small hand-drawn maze: every
//! decision the run state machine takes (search, the way back, the fast
//! run), with the time on the board's clock.
//!
//! `cargo run --release -p firmware-core --example search`
//!
//! The mock board steps the motors without physics and reads the walls of
//! the cell the firmware believes it is entering after every step; the
//! physics twin (`mousetwin run`) is the same firmware on a rapier board.

use firmware_core::mock::{MockBoard, THESIS};
use firmware_core::{
    Cell, CellSet, Dir, Firmware, Maze, Rel, RunState, SearchConfig, Side, Strategy, Tables, Walls,
};

/// A 4 × 4 maze in the mazefiles text format: start bottom left, facing
/// north; goal `G`.
const MAZE: &str = "\
o---o---o---o---o
|           |   |
o   o   o   o   o
|   |   | G     |
o   o---o---o   o
|   |           |
o   o   o---o   o
|   |           |
o---o---o---o---o";

/// The maze of `MAZE` and its goal.
fn parse() -> (Maze, Cell) {
    let rows: Vec<&[u8]> = MAZE.lines().map(str::as_bytes).collect();
    let (w, h) = ((rows[0].len() - 1) / 4, (rows.len() - 1) / 2);
    let mut maze = Maze::new(w, h).expect("4 x 4 fits");
    let mut goal = Cell::new(0, 0);
    for y in 0..h {
        for x in 0..w {
            let r = 2 * (h - 1 - y) + 1;
            let cell = Cell::new(x as u8, y as u8);
            maze.set_wall(cell, Dir::West, rows[r][4 * x] == b'|');
            maze.set_wall(cell, Dir::East, rows[r][4 * x + 4] == b'|');
            maze.set_wall(cell, Dir::North, rows[r - 1][4 * x + 1] == b'-');
            maze.set_wall(cell, Dir::South, rows[r + 1][4 * x + 1] == b'-');
            if rows[r][4 * x + 2] == b'G' {
                goal = cell;
            }
        }
    }
    (maze, goal)
}

/// What the receivers see in `cell` facing `heading`.
fn walls(maze: &Maze, cell: Cell, heading: Dir) -> Walls {
    let wall = |rel| maze.side(cell, heading.turn(rel)) == Side::Wall;
    Walls {
        left: wall(Rel::Left),
        front: wall(Rel::Front),
        right: wall(Rel::Right),
    }
}

fn main() {
    let (maze, goal) = parse();
    let mut goals = CellSet::new();
    goals.insert(goal);
    let search = SearchConfig {
        width: maze.width(),
        height: maze.height(),
        start: Cell::new(0, 0),
        heading: Dir::North,
        goals,
        strategy: Strategy::FloodFrl,
        trips: 4,
    };
    let tables = Tables::new(&THESIS);
    let mut fw = Firmware::new(THESIS, &tables, &search).expect("the thesis robot fits");
    let mut hw = MockBoard::new(THESIS.timer_hz);
    // What the receivers detect, at the settings the firmware asked for.
    let seen = |fw: &Firmware, hw: &MockBoard| {
        hw.receivers(walls(&maze, fw.brain().position(), fw.brain().heading()))
    };
    // The start key, then a full wall vote at rest (the wall levels are
    // read every other period): 64 periods.
    fw.start(&mut hw);
    for _ in 0..64 {
        let detected = seen(&fw, &hw);
        fw.on_sensors(detected, &mut hw);
    }
    let mut last = None;
    loop {
        let now = (fw.state(), fw.brain().position(), fw.brain().heading());
        if last != Some(now) {
            let t = hw.now() as f64 / THESIS.timer_hz as f64;
            let (state, cell, heading) = now;
            println!(
                "{t:7.2} s  {:<22} next cell ({}, {}) facing {heading:?}",
                state.name(),
                cell.x,
                cell.y
            );
            last = Some(now);
        }
        if !hw.fire_next(&mut fw) {
            // Nothing moving: the main loop decides what comes next, if
            // anything, and its next pass releases it to the motors.
            fw.poll(&mut hw);
            fw.poll(&mut hw);
            if hw.due.iter().all(Option::is_none) {
                break;
            }
            continue;
        }
        let detected = seen(&fw, &hw);
        fw.on_sensors(detected, &mut hw);
        fw.poll(&mut hw);
    }
    let outcome = fw.outcome().map_or("unfinished", |o| o.name());
    println!(
        "search: {outcome}; fast runs: {}; state: {}; net steps left/right: {:?}",
        fw.fast_runs_done(),
        fw.state().name(),
        hw.steps
    );
    assert_eq!(fw.state(), RunState::Done, "the run ends at rest");
}
