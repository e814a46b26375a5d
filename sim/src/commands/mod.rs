//! The subcommands of `mousetwin`, one file each (a struct whose doc
//! comment is its help and whose `run` does it), and what they share:
//! loading mazes and scenes, the logs a run is recorded to, progress bars,
//! Ctrl-C.

pub mod batch;
pub mod bench;
pub mod compare;
pub mod maze;
pub mod mms;
pub mod parallel;
pub mod report;
pub mod run;
pub mod solve;
pub mod sweep;
pub mod validate;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result, bail};
use firmware_core::Strategy;
use indicatif::{ProgressBar, ProgressStyle};
use mousetwin::log::mcap::McapLog;
use mousetwin::log::record::Recorder;
use mousetwin::log::rerun::{RerunLog, Sink};
use mousetwin::mazefile::{self, Format, MazeFile};
use mousetwin::scene;

/// The project's default maze, made by `mousetwin maze generate --seed 2013`.
const DEFAULT_MAZE: &str = include_str!("../../../scenes/mazes/twin-2013.txt");
const DEFAULT_MAZE_NAME: &str = "scenes/mazes/twin-2013.txt (embedded)";

/// A strategy by its name, for clap.
pub fn parse_strategy(s: &str) -> Result<Strategy, String> {
    Strategy::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = Strategy::ALL.iter().map(|s| s.name()).collect();
        format!(
            "unknown algorithm '{s}'; expected one of {}",
            names.join(", ")
        )
    })
}

/// The maze file at `path`, or the embedded default maze.
pub fn load_maze(path: Option<&Path>) -> Result<MazeFile> {
    match path {
        Some(p) => Ok(mazefile::read(p)?),
        None => Ok(mazefile::parse(
            DEFAULT_MAZE,
            DEFAULT_MAZE_NAME,
            Format::Mazefiles,
        )?),
    }
}

/// The scene at `path` (else the built-in one), with `maze` swapped in.
pub fn load_scene(path: Option<&Path>, maze: Option<&Path>) -> Result<scene::Loaded> {
    let mut loaded = match path {
        Some(p) => scene::load(p)?,
        None => scene::builtin(),
    };
    if let Some(m) = maze {
        loaded.maze = mazefile::read(m)?;
    }
    Ok(loaded)
}

/// A progress bar on standard error when it is a terminal (else hidden).
pub fn progress(len: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// Every maze file under `paths`, read; the count of those that failed
/// (each reported on standard error).
pub fn read_mazes(paths: &[PathBuf]) -> Result<(Vec<MazeFile>, usize)> {
    let files = mousetwin::maze::maze_paths(paths).context("listing maze files")?;
    if files.is_empty() {
        bail!("no maze files (.txt, .maze, .map, .num) under the given paths");
    }
    let mut mazes = Vec::new();
    let mut failed = 0;
    for r in mousetwin::maze::read_all(&files) {
        match r {
            Ok(m) => mazes.push(m),
            Err(e) => {
                eprintln!("skipped: {e}");
                failed += 1;
            }
        }
    }
    Ok((mazes, failed))
}

/// Writes `text` to `path`, or to standard output.
pub fn write_out(path: Option<&Path>, text: &str) -> Result<()> {
    match path {
        Some(p) => std::fs::write(p, text).with_context(|| format!("writing {}", p.display())),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

/// Set by Ctrl-C once [`stop_on_ctrl_c`] has installed its handler.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Installs the Ctrl-C handler (once) and returns the flag it sets: a
/// long command checks it, stops promptly, and finishes what it writes.
pub fn stop_on_ctrl_c() -> Result<&'static AtomicBool> {
    static INSTALLED: OnceLock<Result<(), String>> = OnceLock::new();
    INSTALLED
        .get_or_init(|| {
            ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::Relaxed))
                .map_err(|e| e.to_string())
        })
        .clone()
        .map_err(anyhow::Error::msg)
        .context("installing the Ctrl-C handler")?;
    Ok(&INTERRUPTED)
}

/// Where a run is recorded.
#[derive(clap::Args, Default)]
pub struct LogArgs {
    /// Record the run to this MCAP file (Foxglove schemas; open it in
    /// Foxglove or `rerun FILE.mcap`).
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// Record the run to this Rerun file (`rerun FILE.rrd`).
    #[arg(long, value_name = "FILE.rrd")]
    pub rerun: Option<PathBuf>,
    /// Start a Rerun viewer (`rerun` on the PATH) and stream the run to it.
    #[arg(long)]
    pub spawn: bool,
    /// Stream the run to a Rerun viewer already running at this gRPC URL
    /// (e.g. rerun+http://127.0.0.1:9876/proxy).
    #[arg(long, value_name = "URL")]
    pub connect: Option<String>,
}

/// The logs a command's flags ask for.
pub struct Logs {
    mcap: Option<McapLog>,
    rerun: Option<RerunLog>,
}

impl Logs {
    /// Opens the logs `args` ask for.
    pub fn open(args: &LogArgs) -> Result<Logs> {
        let mcap = args.mcap.as_deref().map(McapLog::create).transpose()?;
        let mut sinks: Vec<Sink> = args.rerun.iter().cloned().map(Sink::File).collect();
        if args.spawn {
            sinks.push(Sink::Spawn);
        }
        sinks.extend(args.connect.iter().cloned().map(Sink::Connect));
        let rerun = (!sinks.is_empty())
            .then(|| RerunLog::new(&sinks))
            .transpose()?;
        Ok(Logs { mcap, rerun })
    }

    /// The open logs, as recorders for a run.
    pub fn recorders(&mut self) -> Vec<&mut dyn Recorder> {
        let mut out: Vec<&mut dyn Recorder> = Vec::new();
        if let Some(m) = self.mcap.as_mut() {
            out.push(m);
        }
        if let Some(r) = self.rerun.as_mut() {
            out.push(r);
        }
        out
    }

    /// Finishes every log (its summary, its index).
    pub fn finish(&mut self) -> Result<()> {
        for r in self.recorders() {
            r.finish()?;
        }
        Ok(())
    }
}
