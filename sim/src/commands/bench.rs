//! `mousetwin bench`: host-time benchmarks, reported and never asserted.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Subcommand;
use firmware_core::Strategy;
use mousetwin::grid;
use mousetwin::scene;
use mousetwin::study::compare;

use super::{load_scene, parse_strategy, progress, read_mazes};

/// Benchmarks (host time; reported, never asserted).
#[derive(clap::Args)]
pub struct Bench {
    #[command(subcommand)]
    command: BenchCommand,
}

#[derive(Subcommand)]
enum BenchCommand {
    /// Host time of the brain's full search (to the goal, extra search, back).
    Search {
        /// Maze files or folders.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Strategy to time.
        #[arg(long, default_value = "optimal", value_parser = parse_strategy)]
        algorithm: Strategy,
        /// Timed repetitions per maze (the median is reported).
        #[arg(long, default_value_t = 5)]
        repeat: usize,
    },
    /// Real-time factor: the closed loop against bare rapier stepping with
    /// the same colliders and ray casts, in one run.
    Realtime {
        /// Scene file (default: the built-in scene).
        scene: Option<PathBuf>,
        /// Times each way this many times, in turn, and keeps the fastest.
        #[arg(long, default_value_t = 3)]
        repeat: usize,
    },
}

impl Bench {
    /// Runs the benchmark asked for.
    pub fn run(self) -> Result<ExitCode> {
        match self.command {
            BenchCommand::Search {
                paths,
                algorithm,
                repeat,
            } => search(&paths, algorithm, repeat.max(1)),
            BenchCommand::Realtime { scene, repeat } => {
                realtime(&load_scene(scene.as_deref(), None)?, repeat)
            }
        }
    }
}

/// Host time of full grid-twin searches, the median per maze.
fn search(paths: &[PathBuf], algorithm: Strategy, repeat: usize) -> Result<ExitCode> {
    let (mazes, _) = read_mazes(paths)?;
    let settings = grid::Settings::builtin();
    let bar = progress(mazes.len());
    let mut per_search = Vec::new();
    for m in &mazes {
        let mut times = Vec::new();
        for _ in 0..repeat {
            let t = Instant::now();
            let r = grid::run(m, algorithm, &settings);
            times.push(t.elapsed().as_secs_f64() * 1e3);
            std::hint::black_box(&r);
        }
        per_search.push(compare::summarise(&times).map_or(0.0, |s| s.median));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let s = compare::summarise(&per_search).context("no mazes")?;
    println!(
        "{} full searches ({}), host time per search: median {:.3} ms, mean {:.3} ms, p90 {:.3} ms",
        s.n,
        algorithm.name(),
        s.median,
        s.mean,
        s.p90
    );
    println!(
        "kerikun11 MazeLib reference: 24 ms per search, measured once (session 3, on this machine when it was busier): ratio MazeLib / mousetwin = {:.1}x, indicative only",
        24.0 / s.median
    );
    Ok(ExitCode::SUCCESS)
}

/// The real-time factors of the closed loop, bare rapier and logging.
fn realtime(loaded: &scene::Loaded, repeat: usize) -> Result<ExitCode> {
    let dir = std::env::temp_dir().join(format!("mousetwin-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let result = mousetwin::study::bench::realtime(loaded, &dir, repeat);
    let size = |name: &str| std::fs::metadata(dir.join(name)).map_or(0, |m| m.len());
    let (mcap, rrd) = (size("bench.mcap"), size("bench.rrd"));
    // The logs are only timed; a failure to remove them changes nothing.
    let _ = std::fs::remove_dir_all(&dir);
    let r = result?;
    println!(
        "simulated {:.1} s: closed loop {:.3} s of CPU ({:.0}× real time), bare rapier + rays {:.3} s ({:.0}× real time); closed loop costs {:.2}× bare rapier",
        r.simulated_s,
        r.closed_loop_s,
        r.closed_factor(),
        r.bare_s,
        r.bare_factor(),
        r.overhead()
    );
    println!(
        "logging: MCAP ({:.1} MB) {:.3} s, Rerun ({:.1} MB) {:.3} s, both {:.3} s of CPU ({:.0}× real time): {:.2}× the closed loop without logs",
        mcap as f64 / 1e6,
        r.mcap_s,
        rrd as f64 / 1e6,
        r.rerun_s,
        r.logged_s,
        r.simulated_s / r.logged_s,
        r.logging_cost()
    );
    Ok(ExitCode::SUCCESS)
}
