//! Grid mode: a mouse program on a maze under mms's rules exactly (the
//! true walls, the start at (0, 0) facing north, the goal the centre,
//! mms's statistics), headless and as fast as the mouse answers.

use std::sync::atomic::AtomicBool;

use super::MmsReport;
use super::protocol::Command;
use super::rules::{Rules, TrueWalls, WallSource};
use super::session::{Ending, Limits, Session};
use crate::mazefile::MazeFile;

/// Runs the mouse program `command` on `file` under mms's rules.
pub fn run(
    file: &MazeFile,
    command: &[String],
    limits: Limits,
    stop: Option<&AtomicBool>,
) -> MmsReport {
    let name = file.name.clone();
    if let Some(c) = file.maze.cells().find(|&c| !file.maze.is_fully_known(c)) {
        let why = format!(
            "{name}: cell ({}, {}) has unknown walls; mms needs a fully known maze",
            c.x, c.y
        );
        return MmsReport::failed(name, "grid", why);
    }
    let walls = TrueWalls(&file.maze);
    let mut session = match Session::start(command, walls.size(), limits, stop) {
        Ok(s) => s,
        Err(e) => {
            let why = format!("cannot start the mouse '{}': {e}", command.join(" "));
            return MmsReport::failed(name, "grid", why);
        }
    };
    let mut rules = Rules::new();
    let ending = serve(&mut session, &mut rules, &walls);
    MmsReport::of(name, "grid", session, &rules, &ending)
}

/// Answers the mouse until its run ends.
fn serve(session: &mut Session, rules: &mut Rules, walls: &dyn WallSource) -> Ending {
    let size = walls.size();
    loop {
        let cmd = match session.next_command() {
            Ok(c) => c,
            Err(e) => return e,
        };
        let reply = match cmd {
            Command::MazeWidth => size.0.to_string(),
            Command::MazeHeight => size.1.to_string(),
            Command::Wall { look, half_steps } => rules.wall(walls, look, half_steps).to_string(),
            Command::Move { half_steps } => {
                if let Err(e) = session.count_move() {
                    return e;
                }
                let ok = rules.forward(walls, half_steps);
                (if ok { "ack" } else { "crash" }).to_string()
            }
            Command::Turn(t) => {
                if let Err(e) = session.count_move() {
                    return e;
                }
                rules.turn(size, t);
                "ack".into()
            }
            // Nobody presses a reset button on a headless run.
            Command::WasReset => "false".into(),
            Command::AckReset => {
                rules.ack_reset();
                "ack".into()
            }
            Command::GetStat(s) => rules.stats.reply(s),
            // The session applies the annotations itself.
            _ => continue,
        };
        if let Err(e) = session.reply(&reply) {
            return e;
        }
        if let Some(n) = session.limits().runs
            && rules.stats.runs_finished >= n
        {
            return Ending::Runs(n);
        }
    }
}
