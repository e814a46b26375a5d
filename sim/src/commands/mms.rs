//! `mousetwin mms`: host an mms mouse program, and `mousetwin mms-mouse`:
//! the firmware's brain as one.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Result, bail};
use firmware_core::Strategy;
use mousetwin::log::record::Recorder;
use mousetwin::mazefile::MazeFile;
use mousetwin::mms::session::Limits;
use mousetwin::mms::{self, MmsReport};

use super::parallel::{line_writer, pool, run_all};
use super::{LogArgs, Logs, load_scene, parse_strategy, read_mazes, stop_on_ctrl_c};

/// Host an mms mouse program (any language, mackorone/mms's protocol on
/// its stdin/stdout; its stderr is its log) on one maze or many.
///
/// Grid mode follows mms's rules exactly: the true walls, the start at
/// (0, 0) facing north, the goal the centre, mms's statistics and score.
/// With --physics the thesis robot drives the mouse's moves in the rapier
/// maze through the unchanged firmware, and wall queries are answered
/// from what its sensors read. One JSON line per maze (standard output
/// or --output), a summary on standard error; the exit status is
/// non-zero when a maze was not solved (in physics mode: not cleanly).
///
/// Example: mousetwin mms ../shared/mazes/classic/japan2013ef.txt -- python3 mouse.py
#[derive(clap::Args)]
pub struct Mms {
    /// Maze files or folders (default: the scene's maze).
    mazes: Vec<PathBuf>,
    /// The mouse program and its arguments, after `--`.
    #[arg(last = true, required = true, value_name = "COMMAND")]
    command: Vec<String>,
    /// Drive the physical thesis robot (the firmware's motion, posture
    /// control and sensing) instead of mms's grid rules.
    #[arg(long)]
    physics: bool,
    /// Scene of the physics mode: robot, profile, faults, seed (default:
    /// the built-in scene).
    #[arg(long, value_name = "SCENE")]
    scene: Option<PathBuf>,
    /// Seconds the host waits for the mouse's next line before it ends
    /// the run.
    #[arg(long, default_value_t = 5.0, value_name = "S")]
    timeout: f64,
    /// End the run once the mouse has finished this many start-to-centre
    /// runs (default: when the mouse exits).
    #[arg(long, value_name = "N")]
    runs: Option<u32>,
    /// Most moves and turns in a run.
    #[arg(long, default_value_t = 100_000, value_name = "N")]
    max_moves: u32,
    /// Mouse programs run at once, one per maze (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
    /// Write the JSON lines to this file instead of standard output.
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Draw the maze, the mouse's own walls, colours and texts, and (in
    /// physics mode) the path driven to this SVG file (one maze only).
    #[arg(long, value_name = "FILE.svg")]
    picture: Option<PathBuf>,
    /// Physics mode, one maze: at each decision, print where the robot is
    /// against where the firmware believes it is (standard error).
    #[arg(long)]
    trace: bool,
    /// Physics mode's logs (one maze only).
    #[command(flatten)]
    logs: LogArgs,
}

impl Mms {
    /// Runs the command.
    pub fn run(self) -> Result<ExitCode> {
        // A mouse that stops reading must not end the host with SIGPIPE.
        // SAFETY: setting a signal's disposition; no handler runs.
        unsafe {
            libc::signal(libc::SIGPIPE, libc::SIG_IGN);
        }
        if !(self.timeout > 0.0 && self.timeout.is_finite()) {
            bail!("--timeout must be a positive number of seconds");
        }
        let limits = Limits {
            timeout: Duration::from_secs_f64(self.timeout),
            lines_per_move: 100_000,
            max_moves: self.max_moves,
            runs: self.runs,
        };
        let base = load_scene(self.scene.as_deref(), None)?;
        let (mazes, unreadable): (Vec<MazeFile>, usize) = if self.mazes.is_empty() {
            (vec![base.maze.clone()], 0)
        } else {
            read_mazes(&self.mazes)?
        };
        if mazes.is_empty() {
            bail!("no maze could be read (each error is above)");
        }
        let single = mazes.len() == 1;
        let logging = self.logs.mcap.is_some()
            || self.logs.rerun.is_some()
            || self.logs.spawn
            || self.logs.connect.is_some();
        if !single && (logging || self.trace || self.picture.is_some()) {
            bail!("--picture, --trace and the logs take one maze");
        }
        if (logging || self.trace) && !self.physics {
            bail!("the logs and --trace are of the physics mode (--physics)");
        }
        let stop = stop_on_ctrl_c()?;
        let out = line_writer(self.output.as_deref())?;
        // One maze's run, in the mode asked for, recorded to `recorders`.
        let run_one = |file: &MazeFile, recorders: &mut [&mut dyn Recorder]| {
            if self.physics {
                let mut loaded = base.clone();
                loaded.maze = file.clone();
                mms::physics::run(
                    &loaded,
                    &self.command,
                    limits,
                    Some(stop),
                    recorders,
                    self.trace,
                )
            } else {
                mms::grid::run(file, &self.command, limits, Some(stop))
            }
        };
        let reports: Vec<MmsReport> = if single {
            let mut logs = Logs::open(&self.logs)?;
            let r = run_one(&mazes[0], &mut logs.recorders());
            logs.finish()?;
            super::parallel::write_line(&out, &r);
            if let Some(p) = &self.picture {
                mms::picture::draw(p, &mazes[0], &r)?;
            }
            vec![r]
        } else {
            let pool = pool(self.jobs)?;
            run_all(&pool, &mazes, &out, stop, |file| {
                Some(run_one(file, &mut []))
            })
            .lines
        };
        summarise(&reports);
        let passed = |r: &MmsReport| {
            r.solved && r.physics.as_ref().is_none_or(|p| p.clean) && r.error.is_none()
        };
        if unreadable > 0 {
            eprintln!("{unreadable} maze file(s) could not be read");
        }
        Ok(if unreadable == 0 && reports.iter().all(passed) {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        })
    }
}

/// The summary on standard error: each maze when there are few, then
/// the totals.
fn summarise(reports: &[MmsReport]) {
    for r in reports.iter().filter(|r| !r.solved || reports.len() <= 10) {
        let physics = r.physics.as_ref().map_or(String::new(), |p| {
            format!(
                ", {}; run times {}",
                if p.clean { "clean" } else { "NOT clean" },
                p.run_times()
            )
        });
        let score = r.stats.get("score").copied().unwrap_or(2000.0);
        let what = match &r.error {
            Some(e) => e.clone(),
            None => format!(
                "{}, score {score}, {} cells, {} turns{physics}; {}; mouse {}",
                if r.solved { "solved" } else { "NOT solved" },
                r.cells,
                r.turns,
                r.ending,
                r.program
            ),
        };
        eprintln!("{}: {what}", r.maze);
        for n in &r.notes {
            eprintln!("  host: {n}");
        }
        if r.bad_lines > 0 {
            eprintln!("  {} bad line(s), the first:", r.bad_lines);
            for b in r.bad_examples.iter().take(3) {
                eprintln!("    line {}: '{}': {}", b.line, b.text, b.why);
            }
        }
    }
    let solved = reports.iter().filter(|r| r.solved).count();
    let clean = reports
        .iter()
        .filter(|r| r.physics.as_ref().is_some_and(|p| p.clean && r.solved))
        .count();
    let mode = reports.first().map_or("grid", |r| r.mode);
    if mode == "physics" {
        eprintln!(
            "{} mazes: {solved} solved, {clean} solved cleanly ({:.1} %)",
            reports.len(),
            100.0 * clean as f64 / reports.len().max(1) as f64
        );
    } else {
        eprintln!("{} mazes: {solved} solved", reports.len());
    }
}

/// The firmware's brain as an mms mouse: run it from mms (its run
/// command) or from `mousetwin mms -- mousetwin mms-mouse`. It speaks
/// the protocol on stdin/stdout: senses with wallLeft/wallFront/wallRight,
/// shows its walls (setWall), step map (setText) and dead ends
/// (setColor), searches, faces out at the start, and makes the
/// least-time fast run, as `mousetwin solve` does; then it exits.
#[derive(clap::Args)]
pub struct MmsMouse {
    /// Search strategy: dfs, bfs, flood-frl, flood-centripetal, optimal.
    #[arg(long, short, default_value = "optimal", value_parser = parse_strategy)]
    algorithm: Strategy,
}

impl MmsMouse {
    /// Runs the command.
    pub fn run(self) -> Result<ExitCode> {
        let settings = mousetwin::grid::Settings::builtin();
        let stdin = std::io::stdin().lock();
        let stdout = std::io::stdout().lock();
        let outcome = mms::brain_mouse::run(
            self.algorithm,
            settings.trips,
            &settings.limits,
            stdin,
            stdout,
        )?;
        eprintln!("search: {}", outcome.name());
        Ok(ExitCode::SUCCESS)
    }
}
