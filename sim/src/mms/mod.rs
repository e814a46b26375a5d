//! mms mice in the twin: the protocol of mackorone/mms (a mouse program
//! talks to the simulator one line at a time on stdin/stdout), hosted on
//! the grid under mms's rules ([`grid`]) or on the physical thesis robot
//! through the unchanged firmware ([`physics`]); and the firmware's own
//! brain as an mms mouse ([`brain_mouse`]).
//!
//! - [`protocol`]: commands and replies, parsed as mms parses them.
//! - [`rules`]: mms's half-step geometry, moves and wall queries.
//! - [`stats`]: mms's scorekeeping, to the digit.
//! - [`annotations`]: the cells as the mouse marks them.
//! - [`program`] and [`session`]: the mouse program, its limits, and why
//!   its run ended.

pub mod annotations;
pub mod brain_mouse;
pub mod grid;
pub mod physics;
pub mod picture;
pub mod program;
pub mod protocol;
pub mod rules;
pub mod session;
pub mod stats;

use std::collections::BTreeMap;

use annotations::Annotations;
use program::Log;
use protocol::Stat;
use rules::Rules;
use session::{BadLine, Ending, Session};

/// How many cells a mouse left annotated.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct Marked {
    /// Cells with a colour.
    pub colors: usize,
    /// Cells with a text.
    pub texts: usize,
    /// Walls set.
    pub walls: usize,
}

/// An mms half-step on the twin's maze, m.
const HALF_STEP_M: f64 = crate::physics::world::CELL_M / 2.0;

/// One mouse's run on one maze, as the host reports it.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MmsReport {
    /// The maze file.
    pub maze: String,
    /// `grid` or `physics`.
    pub mode: &'static str,
    /// Whether the mouse finished a run from the start to the centre
    /// (mms's condition for a score).
    pub solved: bool,
    /// Solved, the run ended normally (the mouse exited, or finished the
    /// runs asked for) and, in physics mode, the robot's run was clean.
    pub ok: bool,
    /// Why the run ended.
    pub ending: String,
    /// How the mouse program ended.
    pub program: String,
    /// mms's statistics as `getStat` gives them (-1: none yet).
    pub stats: BTreeMap<&'static str, f64>,
    /// Start-to-goal runs finished.
    pub runs_finished: u32,
    /// Cells driven (half-steps / 2).
    pub cells: f64,
    /// Turns made (45° and 90° alike).
    pub turns: u32,
    /// Moves that crashed (into a wall, or refused).
    pub crashes: u32,
    /// Lines the mouse sent.
    pub lines: u64,
    /// Lines mms would drop or misread, and the first of them.
    pub bad_lines: u64,
    /// The first bad lines.
    pub bad_examples: Vec<BadLine>,
    /// The host's notes on the mouse's commands (refused moves).
    pub notes: Vec<String>,
    /// The cells the mouse annotated at the end: coloured, labelled, and
    /// the walls it set.
    pub marked: Marked,
    /// The mouse's log (standard error): its last lines.
    pub log: Log,
    /// The physical run's figures (physics mode).
    pub physics: Option<physics::PhysicsPart>,
    /// A maze or a mouse that could not start: why.
    pub error: Option<String>,
    /// The cells as the mouse annotated them (for the picture).
    #[serde(skip)]
    pub annotations: Annotations,
    /// The path driven, m (for the picture).
    #[serde(skip)]
    pub trail: Vec<(f64, f64)>,
    /// The walls the firmware read (physics mode, for the picture).
    #[serde(skip)]
    pub known_walls: Option<firmware_core::Maze>,
}

impl MmsReport {
    /// A report of a run that could not start.
    pub fn failed(maze: String, mode: &'static str, error: String) -> MmsReport {
        MmsReport {
            maze,
            mode,
            solved: false,
            ok: false,
            ending: "did not start".into(),
            program: "-".into(),
            stats: BTreeMap::new(),
            runs_finished: 0,
            cells: 0.0,
            turns: 0,
            crashes: 0,
            lines: 0,
            bad_lines: 0,
            bad_examples: Vec::new(),
            notes: Vec::new(),
            marked: Marked::default(),
            log: Log::default(),
            physics: None,
            error: Some(error),
            annotations: Annotations::default(),
            trail: Vec::new(),
            known_walls: None,
        }
    }

    /// The report of a run that ended for `ending`.
    fn of(
        maze: String,
        mode: &'static str,
        session: Session,
        rules: &Rules,
        ending: &Ending,
    ) -> MmsReport {
        let stats = Stat::ALL
            .iter()
            .map(|&s| (s.name(), rules.stats.reply(s).parse().unwrap_or(-1.0)))
            .collect();
        let (lines, bad, notes) = (session.lines, session.bad.clone(), session.notes.clone());
        let annotations = session.annotations.clone();
        let (program, log) = session.finish();
        let solved = rules.stats.solved();
        MmsReport {
            maze,
            mode,
            solved,
            ok: solved && ending.is_normal(),
            ending: ending.describe(),
            program,
            stats,
            runs_finished: rules.stats.runs_finished,
            cells: rules.half_steps as f64 / 2.0,
            turns: rules.turns,
            crashes: rules.crashes,
            lines,
            bad_lines: bad.0,
            bad_examples: bad.1,
            notes,
            marked: Marked {
                colors: annotations.colors.len(),
                texts: annotations.texts.len(),
                walls: annotations.walls.len(),
            },
            log,
            physics: None,
            error: None,
            annotations,
            trail: rules
                .trail
                .iter()
                .map(|&(x, y)| (x as f64 * HALF_STEP_M, y as f64 * HALF_STEP_M))
                .collect(),
            known_walls: None,
        }
    }
}
