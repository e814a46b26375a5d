//! `mousetwin run`: the whole competition in the physics twin.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};
use mousetwin::log::picture;
use mousetwin::twin::turns::TurnReport;
use mousetwin::twin::{self, TimeSplit, TwinReport};

use super::{LogArgs, Logs, load_scene, stop_on_ctrl_c};

/// The whole competition in the physics twin: search run, fast runs.
#[derive(clap::Args)]
pub struct Run {
    /// Scene file (default: the built-in scenes/default.ron).
    scene: Option<PathBuf>,
    /// Run without a viewer: --spawn and --connect are refused (files
    /// are still written).
    #[arg(long)]
    headless: bool,
    /// Drive this maze file instead of the scene's.
    #[arg(long)]
    maze: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    /// At each decision, print where the mouse is against where the
    /// firmware believes it is (standard error).
    #[arg(long)]
    trace: bool,
    /// Measure every turn of every run: offsets and heading errors at its
    /// cell's edges, the smallest clearance to a wall, peak lateral
    /// acceleration and slip (a table, `turns` in --json, `turn:` events
    /// in the logs).
    #[arg(long)]
    turns: bool,
    #[command(flatten)]
    logs: LogArgs,
    /// Draw the maze, the walls the firmware knew at the end and the
    /// path driven to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    picture: Option<PathBuf>,
}

impl Run {
    /// Runs the command: exits non-zero when the competition failed.
    pub fn run(self) -> Result<ExitCode> {
        if self.headless && (self.logs.spawn || self.logs.connect.is_some()) {
            bail!("--headless runs without a viewer: drop --spawn/--connect, or --headless");
        }
        let loaded = load_scene(self.scene.as_deref(), self.maze.as_deref())?;
        let mut logs = Logs::open(&self.logs)?;
        let recorders = logs.recorders();
        // Ctrl-C while a logged run goes on ends the run and finishes its
        // logs, so that the files stay valid.
        let stop = if recorders.is_empty() {
            None
        } else {
            Some(stop_on_ctrl_c()?)
        };
        let r = twin::run_with(
            &loaded,
            twin::Options {
                trace: self.trace,
                recorders,
                stop,
                turns: self.turns,
                ..Default::default()
            },
        )?;
        logs.finish()?;
        if let Some(p) = &self.picture {
            picture::draw(p, &loaded.maze, &r)?;
        }
        if self.json {
            println!("{}", serde_json::to_string_pretty(&r)?);
        } else {
            print_twin(&r, loaded.robot.grip_margin);
            if self.turns {
                print_turns(&r.turns);
            }
        }
        Ok(if r.ok() {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        })
    }
}

/// The report as a table of runs and a summary.
fn print_twin(r: &TwinReport, grip_margin: f64) {
    println!(
        "maze: {}  robot: {}  algorithm: {}  seed: {}",
        r.maze, r.robot, r.algorithm, r.seed
    );
    println!(
        "{:<7} {:>8} {:>8} {:>6} {:>6} {:>8} {:>9} {:>5} {:>10} {:>9}",
        "run",
        "start s",
        "time s",
        "cells",
        "turns",
        "score s",
        "contacts",
        "lost",
        "slip m/s",
        "lat/μg"
    );
    for run in &r.runs {
        println!(
            "{:<7} {:>8.2} {:>8.2} {:>6} {:>6} {:>8.2} {:>9} {:>5} {:>10.4} {:>9.3}",
            run.kind,
            run.start_s,
            run.time_s,
            run.cells,
            run.turns,
            run.score_s,
            run.contacts,
            run.lost_steps,
            run.peak_slip_m_s,
            run.peak_lateral_mu_g
        );
    }
    for (run, bound) in r.runs.iter().filter_map(|run| Some((run, run.bound_s?))) {
        println!(
            "fast {:.2} s, bound {bound:.2} s, {:.2}× (the least time physics allows on its path)",
            run.time_s,
            run.time_s / bound
        );
        if let Some(envelope) = run.margin_bound_s {
            println!(
                "     at the grip margin ({:.2} of the grip and pull-out torque) the bound is {envelope:.2} s: {:.2}× the firmware's own envelope",
                grip_margin,
                run.time_s / envelope
            );
        }
        if let Some(split) = &run.split {
            println!(
                "     where it is slower than its envelope: {}",
                split_line(split)
            );
        }
    }
    println!(
        "maze time {:.2} s; search outcome: {}; best score {}",
        r.maze_time_s,
        r.outcome.unwrap_or("unfinished"),
        r.best_score_s.map_or("-".into(), |s| format!("{s:.2} s"))
    );
    println!(
        "whole competition: {} wall contacts, {} lost steps, peak slip {:.4} m/s, peak lateral {:.3} μ·g, fast run on the planned path: {}",
        r.contacts,
        r.lost_steps,
        r.peak_slip_m_s,
        r.peak_lateral_mu_g,
        match r.fast_path_followed {
            Some(true) => "yes",
            Some(false) => "NO",
            None => "-",
        }
    );
    let m = &r.mcu;
    println!(
        "main loop: {} passes, the longest {:.2} ms, smallest deadline margin {}, {} stalls",
        m.passes,
        m.longest_pass_ms,
        m.smallest_margin_ms
            .map_or("-".into(), |ms| format!("{ms:.2} ms")),
        m.stalls
    );
    let rx = &r.receivers;
    if let Some(share) = rx.missed_share().filter(|&s| s > 0.0 || rx.guarded) {
        println!(
            "receivers: {:.1} % of {} side-wall readings in the search missed their wall{}",
            100.0 * share,
            rx.wall_reads,
            if rx.guarded {
                "; the fast runs drove guarded (corrections only while cruising)"
            } else {
                ""
            }
        );
    }
    let i = &r.injected;
    if r.touches > 0 || *i != Default::default() || r.mislocalised_s.is_some() {
        println!(
            "faults: {} dropouts, {} glints, {} stuck samples, {} steps dropped; mislocalised: {}; touches: {}",
            i.dropouts,
            i.glints,
            i.stuck_samples,
            i.dropped_steps,
            r.mislocalised_s
                .map_or("no".into(), |t| format!("from t = {t:.2} s")),
            r.touches
        );
    }
    match &r.failure {
        None => println!("result: ok"),
        Some(f) => println!("result: FAILED: {f}"),
    }
}

/// The turn table: a row per turn of every run.
fn print_turns(turns: &[TurnReport]) {
    println!(
        "turns: {} (offsets mm, + left, and heading errors ° at the cell's entry and exit edges)",
        turns.len()
    );
    println!(
        "{:<7} {:>8} {:>9} {:<6} {:>8} {:>7} {:>8} {:>7} {:>10} {:>7} {:>8}",
        "run",
        "t s",
        "cell",
        "turn",
        "in mm",
        "in °",
        "out mm",
        "out °",
        "clear mm",
        "lat/μg",
        "slip m/s"
    );
    for t in turns {
        println!(
            "{:<7} {:>8.2} {:>9} {:<6} {:>+8.1} {:>+7.2} {:>+8.1} {:>+7.2} {:>10.1} {:>7.3} {:>8.4}",
            t.run,
            t.t_s,
            format!("({}, {})", t.cell.0, t.cell.1),
            t.turn,
            t.entry_offset_mm,
            t.entry_heading_deg,
            t.exit_offset_mm,
            t.exit_heading_deg,
            t.clearance_mm,
            t.peak_lateral_mu_g,
            t.peak_slip_m_s
        );
    }
}

/// Each kind of cell of a fast run's split: the time it lost against its
/// envelope, the cells, and its time over the envelope's.
pub fn split_line(split: &TimeSplit) -> String {
    let parts: Vec<String> = split
        .parts()
        .iter()
        .filter(|(_, p)| p.cells > 0)
        .map(|(name, p)| {
            format!(
                "{name} {:+.2} s ({} cells, {:.2}×)",
                p.run_s - p.envelope_s,
                p.cells,
                p.run_s / p.envelope_s
            )
        })
        .collect();
    parts.join(", ")
}
