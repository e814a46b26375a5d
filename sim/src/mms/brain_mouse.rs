//! The firmware's brain as an mms mouse (`mousetwin mms-mouse`): the
//! unchanged search of the firmware, sensing through `wallLeft`,
//! `wallFront` and `wallRight` and moving with `turnLeft`, `turnRight`
//! and `moveForward`, then the least-time fast run, as the grid twin
//! (`mousetwin solve`) drives them. On the way it shows what it thinks:
//! `setWall` for each wall it learns, the step map as cell texts, the
//! cells it marks dead in dark grey, the fast run's cells in green.

use std::io::{BufRead, Write};

use anyhow::{Context, Result, bail};
use firmware_core::{
    Brain, Cell, CellSet, Decision, Dir, MotionLimits, Move, Outcome, Rel, RouteKind, SearchConfig,
    Side, Strategy, UNREACHABLE, Walls,
};

use super::rules::in_centre;

/// The protocol's two pipes, and what the mouse has shown.
struct Link<R, W> {
    input: R,
    output: W,
    /// Step values shown as cell texts (None: nothing shown).
    steps: Vec<Option<u16>>,
    dead: CellSet,
    width: usize,
}

impl<R: BufRead, W: Write> Link<R, W> {
    fn send(&mut self, line: &str) -> Result<()> {
        writeln!(self.output, "{line}")
            .and_then(|()| self.output.flush())
            .context("writing to the simulator")
    }

    fn ask(&mut self, line: &str) -> Result<String> {
        self.send(line)?;
        let mut reply = String::new();
        if self
            .input
            .read_line(&mut reply)
            .context("reading the simulator")?
            == 0
        {
            bail!("the simulator closed the connection after '{line}'");
        }
        Ok(reply.trim().to_string())
    }

    fn ask_bool(&mut self, line: &str) -> Result<bool> {
        match self.ask(line)?.as_str() {
            "true" => Ok(true),
            "false" => Ok(false),
            other => bail!("'{line}' was answered '{other}', not true or false"),
        }
    }

    fn ask_int(&mut self, line: &str) -> Result<usize> {
        let reply = self.ask(line)?;
        reply
            .parse()
            .with_context(|| format!("'{line}' was answered '{reply}', not a size"))
    }

    /// A turn by `rel` (a half turn is two right turns, as mms counts it).
    fn turn(&mut self, rel: Rel) -> Result<()> {
        let turns: &[&str] = match rel {
            Rel::Front => &[],
            Rel::Right => &["turnRight"],
            Rel::Left => &["turnLeft"],
            Rel::Back => &["turnRight", "turnRight"],
        };
        for t in turns {
            self.expect_ack(t)?;
        }
        Ok(())
    }

    fn expect_ack(&mut self, line: &str) -> Result<()> {
        match self.ask(line)?.as_str() {
            "ack" => Ok(()),
            other => bail!("'{line}' was answered '{other}'"),
        }
    }

    fn drive(&mut self, mv: Move) -> Result<()> {
        self.turn(mv.turn)?;
        self.expect_ack(&format!("moveForward {}", mv.cells))
    }

    /// Shows the walls known around `cell`, the step map and the dead
    /// cells where they changed.
    fn show(&mut self, brain: &Brain, cell: Cell) -> Result<()> {
        for d in Dir::ALL {
            if brain.maze().side(cell, d) == Side::Wall {
                let c = ['n', 'e', 's', 'w'][d as usize];
                self.send(&format!("setWall {} {} {c}", cell.x, cell.y))?;
            }
        }
        for c in brain.maze().cells().collect::<Vec<_>>() {
            let v = brain.step_map().get(c);
            let shown = (v != UNREACHABLE).then_some(v);
            let i = c.y as usize * self.width + c.x as usize;
            if self.steps[i] != shown {
                self.steps[i] = shown;
                match shown {
                    Some(v) => self.send(&format!("setText {} {} {v}", c.x, c.y))?,
                    None => self.send(&format!("clearText {} {}", c.x, c.y))?,
                }
            }
            if brain.dead().contains(c) && !self.dead.contains(c) {
                self.dead.insert(c);
                self.send(&format!("setColor {} {} A", c.x, c.y))?;
            }
        }
        Ok(())
    }
}

/// Runs the brain as an mms mouse on `input`/`output` (the simulator's
/// replies and the mouse's commands): the search with `strategy` and at
/// most `trips` trips out, the turn to face out at the start, and the
/// least-time fast run under `limits`. Returns how the search ended.
pub fn run(
    strategy: Strategy,
    trips: u8,
    limits: &MotionLimits,
    input: impl BufRead,
    output: impl Write,
) -> Result<Outcome> {
    let mut link = Link {
        input,
        output,
        steps: Vec::new(),
        dead: CellSet::new(),
        width: 0,
    };
    let width = link.ask_int("mazeWidth")?;
    let height = link.ask_int("mazeHeight")?;
    link.width = width;
    link.steps = vec![None; width * height];
    let mut goals = CellSet::new();
    for y in 0..height {
        for x in 0..width {
            if in_centre((x as i32, y as i32), (width as i32, height as i32)) {
                goals.insert(Cell::new(x as u8, y as u8));
            }
        }
    }
    let start = Cell::new(0, 0);
    let config = SearchConfig {
        width,
        height,
        start,
        heading: Dir::North,
        goals,
        strategy,
        trips,
    };
    let mut brain = Brain::new(&config)
        .map_err(|e| anyhow::anyhow!("the brain cannot use a {width} × {height} maze: {e:?}"))?;
    let outcome = loop {
        let walls = Walls {
            left: link.ask_bool("wallLeft")?,
            front: link.ask_bool("wallFront")?,
            right: link.ask_bool("wallRight")?,
        };
        let here = brain.position();
        brain.sense(walls);
        let decision = brain.decide();
        link.show(&brain, here)?;
        match decision {
            Decision::Go(mv) => link.drive(mv)?,
            Decision::Finished(outcome) => break outcome,
        }
    };
    if brain.position() == start {
        let out = brain.heading().rel_to(Dir::North);
        link.turn(out)?;
        brain.turn_in_place(out);
    }
    if outcome == Outcome::Solved && brain.plan_fast_run(RouteKind::LeastTime, limits).is_some() {
        loop {
            let mut cell = brain.position();
            let Some(mv) = brain.next_fast_move(RouteKind::LeastTime, limits) else {
                break;
            };
            link.drive(mv)?;
            for _ in 0..mv.cells {
                cell = brain
                    .maze()
                    .neighbour(cell, brain.heading())
                    .unwrap_or(cell);
                link.send(&format!("setColor {} {} G", cell.x, cell.y))?;
            }
        }
    }
    Ok(outcome)
}
