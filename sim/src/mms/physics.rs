//! Physics mode: an mms mouse drives the thesis robot. The firmware's run
//! state machine takes its moves from the mouse through the navigator
//! seam ([`firmware_core::Navigator`]) and drives them with its own
//! motion, posture control and sensing in the rapier maze.
//!
//! How the protocol maps onto the robot, which does not stop at cell
//! centres:
//! - The firmware asks for a move at each decision point, just before it
//!   enters a cell, whose walls its sensors have then read. That is where
//!   the mouse stands in mms's terms: a `moveForward` is answered `ack`
//!   there, and the mouse's wall queries are answered from the firmware's
//!   map (a side not yet read is open), never from the true maze.
//! - Turns are answered at once and cost nothing until the next
//!   `moveForward`, which the firmware drives as one move: a continuous
//!   90° turn, or a stop and pivot for a half turn, then the cells.
//! - A `moveForward N` goes a cell per decision; a wall the firmware reads
//!   ahead on the way ends it there with `crash`, as mms stops a move
//!   short. A move into a wall the firmware knows is refused with `crash`
//!   and the robot does not move.
//! - Half-steps (`moveForwardHalf`, an odd count) and 45° turns are
//!   refused with `crash` and a note in the report: the thesis robot
//!   drives whole cells on the grid.
//! - The handler's touch (after a crash, a stall, or a stop the firmware
//!   made when lost) puts the robot back at the start: the move under way
//!   is answered `crash`, and `wasReset` is true until `ackReset`.
//! - The mouse's thinking takes no simulated time (as a host on a fast
//!   serial link would); its answers are waited for with the timeout.

use std::cell::RefCell;
use std::sync::atomic::AtomicBool;

use firmware_core::{Brain, Cell, Navigator, Rel, Side};

use super::MmsReport;
use super::annotations::Annotations;
use super::protocol::{Command, Look, Turn};
use super::rules::{Rules, SeenWalls, TrueWalls, WallSource};
use super::session::{Ending, Limits, Session};
use crate::log::record::Recorder;
use crate::scene::Loaded;
use crate::twin::{self, RunReport};

/// The physical run's figures, beside mms's statistics.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PhysicsPart {
    /// No wall contact, no lost step, no touch, and the twin saw nothing
    /// go wrong.
    pub clean: bool,
    /// What went wrong in the twin, if anything.
    pub failure: Option<String>,
    /// Wall contacts.
    pub contacts: u32,
    /// Motor steps lost.
    pub lost_steps: u64,
    /// The handler's touches.
    pub touches: u32,
    /// The timed start-to-goal runs (the first is the "search").
    pub runs: Vec<RunReport>,
    /// The best IEEE score (run time + maze time / 30, less 10 s without
    /// a touch), s.
    pub best_score_s: Option<f64>,
    /// Time in the maze, s.
    pub maze_time_s: f64,
    /// How the wall queries were answered.
    pub walls: WallAnswers,
}

impl PhysicsPart {
    /// The run times and scores, for a summary line.
    pub fn run_times(&self) -> String {
        if self.runs.is_empty() {
            return "none".into();
        }
        self.runs
            .iter()
            .map(|r| format!("{} {:.2} s (score {:.2} s)", r.kind, r.time_s, r.score_s))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The wall queries a mouse made in physics mode, against the true maze.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct WallAnswers {
    /// Queries about one side of the cell the mouse stands in that the
    /// firmware had read.
    pub read: u32,
    /// Of those, answers the true maze contradicts.
    pub wrong: u32,
    /// Where each wrong answer was, as `"(x, y) side: answered wall,
    /// open in the maze"` (the first 20).
    pub wrong_at: Vec<String>,
    /// Queries about a side the firmware had not read (answered open).
    pub unread: u32,
    /// Other queries (distances, diagonals), not checked.
    pub other: u32,
}

/// Runs the mouse program `command` on the robot and maze of `loaded`;
/// `trace` prints each decision's position against the firmware's belief
/// (as `mousetwin run --trace`).
pub fn run(
    loaded: &Loaded,
    command: &[String],
    limits: Limits,
    stop: Option<&AtomicBool>,
    recorders: &mut [&mut dyn Recorder],
    trace: bool,
) -> MmsReport {
    let file = &loaded.maze;
    let name = file.name.clone();
    let size = (file.maze.width() as i32, file.maze.height() as i32);
    let session = match Session::start(command, size, limits, stop) {
        Ok(s) => s,
        Err(e) => {
            let why = format!("cannot start the mouse '{}': {e}", command.join(" "));
            return MmsReport::failed(name, "physics", why);
        }
    };
    // The mouse's runs are the runs: the firmware makes none of its own.
    let mut scene = loaded.clone();
    scene.scene.fast_runs = 0;
    let shared = RefCell::new(Annotations::default());
    let mut nav = MouseNavigator {
        session,
        shared: &shared,
        rules: Rules::new(),
        truth: &file.maze,
        size,
        ending: None,
        moving: None,
        expected: None,
        was_reset: false,
        walls: WallAnswers::default(),
    };
    let recorders = recorders
        .iter_mut()
        .map(|r| &mut **r as &mut dyn Recorder)
        .collect();
    let report = twin::run_with(
        &scene,
        twin::Options {
            recorders,
            stop,
            navigator: Some(&mut nav),
            annotations: Some(&shared),
            trace,
            ..Default::default()
        },
    );
    let r = match report {
        Ok(r) => r,
        Err(e) => {
            let _ = nav.session.finish();
            return MmsReport::failed(name, "physics", e.to_string());
        }
    };
    let ending = nav
        .ending
        .clone()
        .unwrap_or_else(|| Ending::Physics(r.failure.clone().unwrap_or("the run ended".into())));
    let clean = r.clean();
    let mut out = MmsReport::of(name, "physics", nav.session, &nav.rules, &ending);
    out.ok &= clean;
    out.trail = r.trajectory.iter().map(|p| (p.x, p.y)).collect();
    out.known_walls = Some(r.known_walls);
    out.physics = Some(PhysicsPart {
        clean,
        failure: r.failure,
        contacts: r.contacts,
        lost_steps: r.lost_steps,
        touches: r.touches,
        runs: r.runs,
        best_score_s: r.best_score_s,
        maze_time_s: r.maze_time_s,
        walls: nav.walls,
    });
    out
}

/// The mouse program as the firmware's navigator.
struct MouseNavigator<'s, 'm> {
    session: Session<'s>,
    /// The mouse's annotations, as the logs see them.
    shared: &'m RefCell<Annotations>,
    /// The mouse's pose and mms's statistics, as the robot drives.
    rules: Rules,
    truth: &'m firmware_core::Maze,
    size: (i32, i32),
    /// Why the mouse's run ended, once it has.
    ending: Option<Ending>,
    /// The cells still to enter of the `moveForward` the robot is driving.
    moving: Option<i32>,
    /// The cell the robot should be entering at the next decision.
    expected: Option<Cell>,
    /// The handler has touched the mouse and it has not acknowledged it.
    was_reset: bool,
    walls: WallAnswers,
}

impl Navigator for MouseNavigator<'_, '_> {
    fn next_move(&mut self, brain: &Brain) -> Option<Rel> {
        if self.ending.is_some() {
            return None;
        }
        let next = self.next(brain);
        if self.shared.borrow().version != self.session.annotations.version {
            *self.shared.borrow_mut() = self.session.annotations.clone();
        }
        match next {
            Ok(rel) => Some(rel),
            Err(ending) => {
                self.ending = Some(ending);
                None
            }
        }
    }
}

impl MouseNavigator<'_, '_> {
    fn next(&mut self, brain: &Brain) -> Result<Rel, Ending> {
        let here = brain.position();
        if self.expected.is_some_and(|c| c != here) {
            // Set down at the start by the handler: the move under way
            // did not end where it should.
            self.was_reset = true;
            if self.moving.take().is_some() {
                self.rules.move_ends(self.size, true);
                self.session.reply("crash")?;
            }
        }
        self.expected = None;
        if let Some(cells_left) = &mut self.moving {
            self.rules.half_step();
            self.rules.half_step();
            *cells_left -= 1;
            let ahead = brain.maze().side(here, brain.heading()) == Side::Wall;
            if *cells_left > 0 && !ahead {
                return Ok(self.drive(brain, Rel::Front));
            }
            let short = *cells_left > 0;
            self.moving = None;
            self.rules.move_ends(self.size, short);
            self.session.reply(if short { "crash" } else { "ack" })?;
            if let Some(n) = self.session.limits().runs
                && self.rules.stats.runs_finished >= n
            {
                return Err(Ending::Runs(n));
            }
        }
        self.serve(brain)
    }

    /// The move into the next cell, `rel` from the robot's heading.
    fn drive(&mut self, brain: &Brain, rel: Rel) -> Rel {
        let dir = brain.heading().turn(rel);
        self.expected = brain.maze().neighbour(brain.position(), dir);
        rel
    }

    /// Answers the mouse until it asks for a move the robot can drive.
    fn serve(&mut self, brain: &Brain) -> Result<Rel, Ending> {
        let seen = SeenWalls(brain.maze());
        loop {
            let reply = match self.session.next_command()? {
                Command::MazeWidth => self.size.0.to_string(),
                Command::MazeHeight => self.size.1.to_string(),
                Command::Wall { look, half_steps } => {
                    let answer = self.rules.wall(&seen, look, half_steps);
                    self.check(brain, look, half_steps, answer);
                    answer.to_string()
                }
                Command::Move { half_steps } => {
                    self.session.count_move()?;
                    match self.start_move(brain, &seen, half_steps) {
                        Some(rel) => return Ok(self.drive(brain, rel)),
                        None => "crash".into(),
                    }
                }
                Command::Turn(t) => {
                    self.session.count_move()?;
                    if matches!(t, Turn::Left45 | Turn::Right45) {
                        self.rules.crashes += 1;
                        self.session.note(format!(
                            "{t:?} refused: the thesis robot turns in quarter turns only"
                        ));
                        "crash".into()
                    } else {
                        self.rules.turn(self.size, t);
                        "ack".into()
                    }
                }
                Command::WasReset => self.was_reset.to_string(),
                Command::AckReset => {
                    if self.was_reset {
                        self.was_reset = false;
                        self.rules.ack_reset();
                    } else {
                        self.session
                            .note("ackReset without a touch: the robot stays where it is".into());
                    }
                    "ack".into()
                }
                Command::GetStat(s) => self.rules.stats.reply(s),
                _ => continue,
            };
            self.session.reply(&reply)?;
        }
    }

    /// A `moveForward`: the turn into it for the robot, or None for a
    /// move refused (answered `crash`, the robot stays).
    fn start_move(&mut self, brain: &Brain, seen: &SeenWalls, half_steps: i32) -> Option<Rel> {
        let dir = self
            .rules
            .pose
            .dir()
            .filter(|_| self.rules.pose.is_square());
        let Some(dir) = dir.filter(|_| half_steps % 2 == 0) else {
            self.rules.crashes += 1;
            self.session.note(format!(
                "a move of {half_steps} half-step(s) refused: the thesis robot drives whole cells \
                 along the grid"
            ));
            return None;
        };
        if self.rules.reach(seen, half_steps) == 0 {
            self.rules.crashes += 1;
            return None;
        }
        self.rules.move_begins(half_steps);
        self.moving = Some(half_steps / 2);
        Some(brain.heading().rel_to(dir))
    }

    /// Counts a wall answer against the true maze, where it is about one
    /// side of the cell at hand.
    fn check(&mut self, brain: &Brain, look: Look, half_steps: i32, answer: bool) {
        let e = (self.rules.pose.eighths + look.eighths()) % 8;
        if half_steps > 1 || e % 2 == 1 || !self.rules.pose.is_square() {
            self.walls.other += 1;
            return;
        }
        let (x, y) = self.rules.pose.cell();
        let dir = firmware_core::Dir::from_index(e / 2);
        let cell = Cell::new(x as u8, y as u8);
        if brain.maze().side(cell, dir) == Side::Unknown {
            self.walls.unread += 1;
            return;
        }
        self.walls.read += 1;
        if TrueWalls(self.truth).wall(x, y, dir) != answer {
            self.walls.wrong += 1;
            if self.walls.wrong_at.len() < 20 {
                let said = |wall: bool| if wall { "wall" } else { "open" };
                self.walls.wrong_at.push(format!(
                    "({x}, {y}) {}: answered {}, {} in the maze",
                    format!("{dir:?}").to_lowercase(),
                    said(answer),
                    said(!answer)
                ));
            }
        }
    }
}
