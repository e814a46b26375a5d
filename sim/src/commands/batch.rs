//! `mousetwin batch`: physics runs over many mazes.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use mousetwin::study::batch::{self, Shard, WorstTurns};
use mousetwin::twin::turns;

use super::parallel::{line_writer, pool, run_all};
use super::{load_scene, stop_on_ctrl_c};

/// Physics runs over many mazes in parallel: JSON lines and a summary.
///
/// One JSON line per maze (to standard output or --output), a progress
/// bar and a summary (on standard error). A maze that fails is recorded
/// and the batch goes on. Ctrl-C stops it: no new maze begins, the runs under way end, and the
/// summary covers the mazes that finished (exit status 130).
#[derive(clap::Args)]
pub struct Batch {
    /// Maze files or folders (read recursively, sorted).
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// Scene whose robot and settings to use (default: built-in).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Threads (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only every N-th maze from the I-th (0 <= I < N), e.g. 0/4,
    /// for a cluster's array jobs.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// Write the JSON lines to this file instead of standard output.
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Measure every turn (as `run --turns`): a summary in each line and
    /// the worst turns of the batch, named by maze, run and time.
    #[arg(long)]
    turns: bool,
}

/// The exit status of a command that Ctrl-C cut short (128 + SIGINT).
pub const INTERRUPTED: u8 = 130;

impl Batch {
    /// Runs the command: exits non-zero when a maze could not be read or
    /// Ctrl-C cut the batch short.
    pub fn run(self) -> Result<ExitCode> {
        let base = load_scene(self.scene.as_deref(), None)?;
        let mut files = mousetwin::maze::maze_paths(&self.paths).context("listing maze files")?;
        if files.is_empty() {
            bail!("no maze files (.txt, .maze, .map, .num) under the given paths");
        }
        if let Some(s) = self.shard {
            files = s.take(files);
        }
        let out = line_writer(self.output.as_deref())?;
        let pool = pool(self.jobs)?;
        let stop = stop_on_ctrl_c()?;
        let done = run_all(&pool, &files, &out, stop, |path| {
            batch::run_maze(&base, path, Some(stop), self.turns)
        });
        let s = batch::Summary::of(&done.lines);
        let threads = pool.current_num_threads();
        if done.interrupted {
            eprintln!(
                "interrupted: {} of {} mazes finished; the summary is theirs",
                done.lines.len(),
                files.len()
            );
        }
        eprintln!(
            "{} mazes ({} solvable, {} unreadable): {} of {} solvable completed cleanly ({:.1} %)",
            s.mazes,
            s.solvable,
            s.errors,
            s.clean,
            s.solvable,
            s.clean_percent()
        );
        if !s.failures.is_empty() {
            let kinds: Vec<_> = s.failures.iter().map(|(k, n)| format!("{k} {n}")).collect();
            eprintln!("failures of solvable mazes: {}", kinds.join(", "));
        }
        if let (Some(a), Some(b)) = (s.mean_search_s, s.mean_fast_s) {
            eprintln!("clean mazes: mean search run {a:.2} s, mean fast run {b:.2} s");
        }
        if let (Some([median, p90]), Some(v)) = (s.over_bound, s.median_search_m_s) {
            eprintln!(
                "clean mazes: fast run over its bound median {median:.3}×, p90 {p90:.3}×; median search speed {v:.3} m/s"
            );
        }
        if let Some([median, p90]) = s.over_envelope {
            eprintln!(
                "clean mazes: fast run over the bound at the grip margin (the firmware's own envelope) median {median:.3}×, p90 {p90:.3}×"
            );
        }
        if let Some(split) = &s.split {
            eprintln!(
                "clean mazes' last fast runs, where they are slower than their envelope: {}",
                super::run::split_line(split)
            );
        }
        eprintln!(
            "main loop: the longest pass {:.2} ms, smallest deadline margin {}, stalls in {} mazes",
            s.longest_pass_ms,
            s.smallest_margin_ms
                .map_or("-".into(), |m| format!("{m:.2} ms")),
            s.stalled
        );
        if s.guarded > 0 {
            eprintln!(
                "fast runs guarded against dropouts (the side receivers missed more of their walls than the profile's dropout_guard) in {} mazes",
                s.guarded
            );
        }
        if let Some(w) = &s.worst_turns {
            print_worst_turns(w);
        }
        eprintln!(
            "{:.0} s simulated in {:.1} s wall time on {threads} threads ({:.0}× real time)",
            s.simulated_s,
            done.wall_s,
            s.simulated_s / done.wall_s.max(1e-9)
        );
        Ok(if done.interrupted {
            ExitCode::from(INTERRUPTED)
        } else if s.errors > 0 {
            ExitCode::FAILURE
        } else {
            ExitCode::SUCCESS
        })
    }
}

/// The batch's worst turns, three of each kind, on standard error.
fn print_worst_turns(w: &WorstTurns) {
    let f = &w.fast;
    eprintln!(
        "{} turns measured; of the {} in fast runs, {} entered more than {}° off their way in and {} more than {} mm beside their line, {} came within {} mm of a wall",
        w.count,
        f.count,
        f.heading_off,
        turns::OFF_HEADING_DEG,
        f.offset_off,
        turns::OFF_OFFSET_MM,
        f.tight,
        turns::TIGHT_MM
    );
    eprintln!("the worst:");
    let kinds = [
        ("least clearance", &w.tightest),
        ("widest exit", &w.widest_exit),
        ("hardest", &w.hardest),
    ];
    for (kind, turns) in kinds {
        for (maze, t) in turns {
            let name = std::path::Path::new(maze)
                .file_name()
                .map_or(maze.clone(), |n| n.to_string_lossy().into_owned());
            eprintln!("  {kind:<16} {name}: {}", turns::line(t));
        }
    }
}
