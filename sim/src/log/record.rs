//! What the twin records of a run, for the logs of [`crate::log::mcap`] and
//! [`crate::log::rerun`]: a frame every 10 ms of simulated time, the
//! firmware's wall and step maps when they change, and the run's events.

use firmware_core::{Maze, StepMap};

use crate::mazefile::MazeFile;
use crate::mms::annotations::Annotations;
use crate::physics::ir::Reading;
use crate::physics::world::Pose;
use crate::robot::Robot;

/// What is fixed for the whole run.
#[derive(Clone, Debug)]
pub struct RunInfo {
    /// Scene file.
    pub scene: String,
    /// Robot name.
    pub robot: String,
    /// Maze name.
    pub maze: String,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// The maze's wall and post rectangles (centre x, centre y, half width,
    /// half height), m.
    pub walls: Vec<(f64, f64, f64, f64)>,
    /// Maze size in cells (width, height).
    pub size: (usize, usize),
    /// The chassis outline, body frame, m.
    pub outline: Vec<(f64, f64)>,
    /// The five sensors' names, in the order of a frame's readings.
    pub sensors: Vec<String>,
}

impl RunInfo {
    /// The run info of `robot` in `file`; `scene` and `robot_name` as the
    /// log should name them.
    pub fn new(
        scene: String,
        robot_name: String,
        seed: u64,
        file: &MazeFile,
        robot: &Robot,
    ) -> RunInfo {
        RunInfo {
            scene,
            robot: robot_name,
            maze: file.name.clone(),
            seed,
            walls: crate::physics::world::wall_boxes(file),
            size: (file.maze.width(), file.maze.height()),
            outline: robot
                .outline_mm
                .iter()
                .map(|&(x, y)| (x / 1000.0, y / 1000.0))
                .collect(),
            sensors: robot.ir.sensors.iter().map(|s| s.name.clone()).collect(),
        }
    }
}

/// One wheel at a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wheel {
    /// Wheel angle, rad.
    pub angle_rad: f64,
    /// Wheel speed, rad/s.
    pub speed_rad_s: f64,
    /// The step rate the firmware drives the motor at, steps/s (negative
    /// backwards, zero when stopped).
    pub step_rate: f64,
    /// Rim speed, m/s.
    pub rim_m_s: f64,
    /// Largest slip speed of the sliding tyre over the last physics step,
    /// m/s (zero while it sticks).
    pub slip_m_s: f64,
}

/// The state of the twin at one instant.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Simulated time, s.
    pub t_s: f64,
    /// The mouse's true pose.
    pub pose: Pose,
    /// The pose the firmware believes: the centre of the cell its brain is
    /// in, facing the brain's heading.
    pub believed: Pose,
    /// Left, right.
    pub wheels: [Wheel; 2],
    /// Lateral acceleration (10 ms mean) over μ·g.
    pub lateral_mu_g: f64,
    /// Forward acceleration of the body (10 ms mean) over μ·g.
    pub forward_mu_g: f64,
    /// Lateral and forward acceleration over μ·g in the physics step of
    /// this frame alone (raw, before the 10 ms mean).
    pub raw_mu_g: (f64, f64),
    /// The latest IR sample.
    pub ir: [Reading; 5],
}

/// Something that happened in the run.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// The mouse left the start cell on a timed run ("search" or "fast").
    RunStart(&'static str),
    /// The mouse entered the goal; the run's time, s.
    Goal(&'static str, f64),
    /// The motors lost steps (how many since the last frame).
    LostSteps(u64),
    /// The chassis touched a wall.
    Contact,
    /// A fault began (what it is).
    Fault(String),
    /// The mouse is farther than the twin allows from where the firmware
    /// believes it is (mm from that cell's edge, as it decides).
    Mislocalised(f64),
    /// The handler's touch number n: the mouse is back at the start, and
    /// why it was picked up.
    Touch(u32, String),
    /// A turn measured (`--turns`): its line of the turn table.
    Turn(String),
    /// The firmware guards its fast runs against dropouts: the share of
    /// its side receivers' wall readings that missed.
    Guarded(f64),
    /// The competition ended; why, if it failed.
    End(Option<String>),
}

/// How serious an event is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Part of a normal run.
    Info,
    /// A contact or lost steps.
    Warning,
    /// The competition failed.
    Error,
}

impl Event {
    /// The event as a log line, with its level.
    pub fn describe(&self) -> (Level, String) {
        match self {
            Event::RunStart(kind) => (Level::Info, format!("{kind} run start")),
            Event::Goal(kind, time) => (Level::Info, format!("{kind} run goal in {time:.3} s")),
            Event::Contact => (Level::Warning, "wall contact".into()),
            Event::Fault(what) => (Level::Warning, format!("fault: {what}")),
            Event::Mislocalised(mm) => (
                Level::Warning,
                format!("mislocalised: {mm:.0} mm from the edge the firmware believes in"),
            ),
            Event::Touch(n, why) => (
                Level::Warning,
                format!("touch {n}: put back at the start after {why}"),
            ),
            Event::LostSteps(n) => (Level::Warning, format!("{n} steps lost")),
            Event::Turn(line) => (Level::Info, format!("turn: {line}")),
            Event::Guarded(share) => (
                Level::Warning,
                format!(
                    "fast runs guarded: {:.1} % of the side receivers' wall readings missed",
                    100.0 * share
                ),
            ),
            Event::End(None) => (Level::Info, "run end".into()),
            Event::End(Some(why)) => (Level::Error, format!("run end: {why}")),
        }
    }
}

/// A log the twin writes a run to. Errors are kept and returned by
/// [`Recorder::finish`], so that a failing disk never stops a run.
pub trait Recorder {
    /// The run begins.
    fn begin(&mut self, info: &RunInfo);
    /// A frame, every 10 ms of simulated time.
    fn frame(&mut self, frame: &Frame);
    /// The firmware's map of walls, when it has changed.
    fn walls(&mut self, t_s: f64, maze: &Maze);
    /// The firmware's step map, when it has changed.
    fn steps(&mut self, t_s: f64, maze: &Maze, map: &StepMap);
    /// An event.
    fn event(&mut self, t_s: f64, event: &Event);
    /// The cells as an mms mouse annotated them (`mousetwin mms`), when
    /// they have changed: its own view of the maze beside the firmware's.
    fn annotations(&mut self, t_s: f64, notes: &Annotations);
    /// Ends the log and writes what remains; the first error met, if any.
    fn finish(&mut self) -> anyhow::Result<()>;
}

/// The known walls of a maze as line segments ((x0, y0), (x1, y1)), m;
/// each side once.
pub fn known_wall_segments(maze: &Maze, cell_m: f64) -> Vec<[(f64, f64); 2]> {
    use firmware_core::{Dir, Side};
    let mut out = Vec::new();
    for c in maze.cells() {
        let (x0, y0) = (c.x as f64 * cell_m, c.y as f64 * cell_m);
        let (x1, y1) = (x0 + cell_m, y0 + cell_m);
        for d in Dir::ALL {
            // South and west sides once per cell; north and east on the
            // far edges only.
            let own = match d {
                Dir::South | Dir::West => true,
                Dir::North => c.y as usize + 1 == maze.height(),
                Dir::East => c.x as usize + 1 == maze.width(),
            };
            if own && maze.side(c, d) == Side::Wall {
                out.push(match d {
                    Dir::South => [(x0, y0), (x1, y0)],
                    Dir::West => [(x0, y0), (x0, y1)],
                    Dir::North => [(x0, y1), (x1, y1)],
                    Dir::East => [(x1, y0), (x1, y1)],
                });
            }
        }
    }
    out
}

/// The colour (r, g, b in 0..1) of an IR ray by its receiver code: grey
/// when nothing is seen, warmer as more thresholds are crossed.
pub fn level_rgb(code: u8) -> (f64, f64, f64) {
    match code.count_ones() {
        0 => (0.6, 0.6, 0.6),
        1 => (1.0, 0.85, 0.0),
        2 => (1.0, 0.45, 0.0),
        _ => (0.9, 0.0, 0.0),
    }
}
