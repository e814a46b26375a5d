//! One mouse program's run as the host sees it: its commands one at a
//! time (annotations and lines mms would drop handled here), its replies,
//! the limits on its behaviour, and why the run ended.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use super::annotations::Annotations;
use super::program::{Log, MAX_LINE, Next, Program};
use super::protocol::{Command, Parsed, parse};

/// Limits on a mouse's behaviour.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// The longest the host waits for the mouse's next line.
    pub timeout: Duration,
    /// Most lines in a row without a move or a turn (more is a flood).
    pub lines_per_move: u32,
    /// Most moves and turns in a run.
    pub max_moves: u32,
    /// Start-to-goal runs after which the host ends the run (None: until
    /// the mouse exits).
    pub runs: Option<u32>,
}

/// Why a mouse's run ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Ending {
    /// The mouse closed its standard output (it exited, most often).
    Exited,
    /// The mouse sent nothing for the timeout.
    Silent(Duration),
    /// The mouse wrote a line too long, or too many lines without moving.
    Flood(String),
    /// The mouse stopped reading its replies.
    ClosedInput,
    /// The move cap was reached.
    MoveCap(u32),
    /// The runs asked for were finished.
    Runs(u32),
    /// Ctrl-C.
    Interrupted,
    /// The physics run ended first (a crash without a touch left, the time
    /// limit): why.
    Physics(String),
}

impl Ending {
    /// A sentence for reports.
    pub fn describe(&self) -> String {
        match self {
            Ending::Exited => "the mouse exited (closed its output)".into(),
            Ending::Silent(t) => format!(
                "timeout: the mouse sent nothing for {:.1} s",
                t.as_secs_f64()
            ),
            Ending::Flood(why) => format!("flood: {why}"),
            Ending::ClosedInput => "the mouse closed its input (stopped reading replies)".into(),
            Ending::MoveCap(n) => format!("move cap: {n} moves and turns"),
            Ending::Runs(n) => format!("{n} start-to-goal run(s) finished"),
            Ending::Interrupted => "interrupted".into(),
            Ending::Physics(why) => format!("the physics run ended: {why}"),
        }
    }

    /// Whether the mouse ended its run as a mouse should: by exiting, or
    /// by finishing the runs asked for.
    pub fn is_normal(&self) -> bool {
        matches!(self, Ending::Exited | Ending::Runs(_))
    }
}

/// A line the mouse sent that mms would drop or misread.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BadLine {
    /// Its number among the mouse's lines (from 1).
    pub line: u64,
    /// What it sent (cut at 200 characters).
    pub text: String,
    /// What is wrong with it.
    pub why: String,
}

/// Bad lines and notes kept for the report (all bad lines are counted).
const KEPT: usize = 10;

/// A mouse program's run.
pub struct Session<'s> {
    program: Program,
    limits: Limits,
    stop: Option<&'s AtomicBool>,
    /// The maze's size, for the annotations.
    size: (i32, i32),
    /// The cells as the mouse annotated them.
    pub annotations: Annotations,
    /// Lines the mouse sent.
    pub lines: u64,
    /// Moves and turns it asked for.
    pub moves: u32,
    since_move: u32,
    /// Lines mms would drop or misread: how many, and the first ones.
    pub bad: (u64, Vec<BadLine>),
    /// Messages from the host about the mouse's commands (refusals).
    pub notes: Vec<String>,
}

impl<'s> Session<'s> {
    /// Starts the mouse program `command` on a `size` maze.
    pub fn start(
        command: &[String],
        size: (i32, i32),
        limits: Limits,
        stop: Option<&'s AtomicBool>,
    ) -> std::io::Result<Session<'s>> {
        Ok(Session {
            program: Program::spawn(command)?,
            limits,
            stop,
            size,
            annotations: Annotations::default(),
            lines: 0,
            moves: 0,
            since_move: 0,
            bad: (0, Vec::new()),
            notes: Vec::new(),
        })
    }

    /// The limits the run is under.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The mouse's next command that has a reply (annotations are applied
    /// on the way, bad lines reported), or why the run ends.
    pub fn next_command(&mut self) -> Result<Command, Ending> {
        loop {
            if self.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                return Err(Ending::Interrupted);
            }
            let line = match self.program.next(self.limits.timeout) {
                Next::Line(l) => l,
                Next::Silent => return Err(Ending::Silent(self.limits.timeout)),
                Next::Closed => return Err(Ending::Exited),
                Next::TooLong => {
                    return Err(Ending::Flood(format!("a line over {MAX_LINE} bytes")));
                }
            };
            self.lines += 1;
            self.since_move += 1;
            if self.since_move > self.limits.lines_per_move {
                return Err(Ending::Flood(format!(
                    "{} lines without a move or a turn",
                    self.limits.lines_per_move
                )));
            }
            let cmd = match parse(&line) {
                Parsed::Command(c) => c,
                Parsed::Malformed(c, why) => {
                    self.bad_line(&line, why);
                    c
                }
                Parsed::Invalid(why) => {
                    self.bad_line(&line, why);
                    continue;
                }
            };
            if self.annotations.apply(&cmd, self.size) {
                continue;
            }
            return Ok(cmd);
        }
    }

    /// Counts a move or a turn; past the move cap the run ends.
    pub fn count_move(&mut self) -> Result<(), Ending> {
        self.since_move = 0;
        self.moves += 1;
        if self.moves > self.limits.max_moves {
            return Err(Ending::MoveCap(self.limits.max_moves));
        }
        Ok(())
    }

    /// Sends a reply; an error ends the run.
    pub fn reply(&mut self, text: &str) -> Result<(), Ending> {
        self.program.reply(text).map_err(|_| Ending::ClosedInput)
    }

    /// A note about the mouse's commands, for its log in the report.
    pub fn note(&mut self, text: String) {
        if self.notes.len() < KEPT {
            self.notes.push(text);
        }
    }

    fn bad_line(&mut self, line: &str, why: String) {
        self.bad.0 += 1;
        if self.bad.1.len() < KEPT {
            self.bad.1.push(BadLine {
                line: self.lines,
                text: line.chars().take(200).collect(),
                why,
            });
        }
    }

    /// Ends the program: how it ended, and its log.
    pub fn finish(self) -> (String, Log) {
        self.program.finish(Duration::from_millis(500))
    }
}
