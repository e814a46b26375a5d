//! `mousetwin sweep`: a scene over the cross product of parameter values.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use mousetwin::study::sweep::{self, Param, Row};

use super::batch::INTERRUPTED;
use super::parallel::{line_writer, pool, run_all};
use super::{load_scene, stop_on_ctrl_c};

/// A scene over the cross product of parameter values.
///
/// Each combination runs on the scene's maze or on --mazes: the batch's
/// JSON lines with the values, a summary per combination, and a plot.
/// Ctrl-C stops it as it stops a batch.
#[derive(clap::Args)]
pub struct Sweep {
    /// Scene file (default: the built-in scene).
    scene: Option<PathBuf>,
    /// A parameter and its values, as the RON files name it, e.g.
    /// robot.profiles.fast.fast_top_speed=600,800,1000 or scene.seed=1,2,3; repeat for a
    /// cross product.
    #[arg(long = "set", required = true, value_name = "NAME=V1,V2,...")]
    set: Vec<Param>,
    /// Run every combination on these maze files or folders instead of
    /// the scene's maze.
    #[arg(long, num_args = 1..)]
    mazes: Vec<PathBuf>,
    /// Threads (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
    /// Write the JSON lines to this file instead of standard output.
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Plot the mean fast-run time and the failure rate against a
    /// parameter to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// The parameter of the plot's x axis (default: the first --set).
    #[arg(long, value_name = "NAME")]
    plot_x: Option<String>,
}

impl Sweep {
    /// Runs the command: exits non-zero when Ctrl-C cut it short.
    pub fn run(self) -> Result<ExitCode> {
        let base = load_scene(self.scene.as_deref(), None)?;
        let combos = sweep::combinations(&self.set);
        // Every combination must make a valid robot and scene before any runs.
        for c in &combos {
            sweep::apply(&base, c).map_err(anyhow::Error::msg)?;
        }
        let files: Vec<Option<PathBuf>> = if self.mazes.is_empty() {
            vec![None]
        } else {
            mousetwin::maze::maze_paths(&self.mazes)
                .context("listing maze files")?
                .into_iter()
                .map(Some)
                .collect()
        };
        let jobs: Vec<_> = combos
            .iter()
            .flat_map(|c| files.iter().map(move |f| (c, f)))
            .collect();
        let out = line_writer(self.output.as_deref())?;
        let pool = pool(self.jobs)?;
        let stop = stop_on_ctrl_c()?;
        let done = run_all(&pool, &jobs, &out, stop, |(combo, maze)| {
            sweep::run_combination(&base, combo, maze.as_deref(), Some(stop))
        });
        let rows = sweep::rows(&combos, &done.lines);
        if done.interrupted {
            eprintln!(
                "interrupted: {} of {} runs finished; the summary is theirs",
                done.lines.len(),
                jobs.len()
            );
        }
        print_rows(&rows);
        let simulated: f64 = done.lines.iter().map(|l| l.line.maze_time_s).sum();
        eprintln!(
            "{} runs, {simulated:.0} s simulated in {:.1} s wall time on {} threads",
            done.lines.len(),
            done.wall_s,
            pool.current_num_threads()
        );
        if let Some(path) = &self.plot {
            let x = self.plot_x.unwrap_or_else(|| self.set[0].name.clone());
            sweep::plot(path, &x, &rows)?;
            eprintln!("plot: {}", path.display());
        }
        Ok(if done.interrupted {
            ExitCode::from(INTERRUPTED)
        } else {
            ExitCode::SUCCESS
        })
    }
}

/// A summary line per combination (standard error).
fn print_rows(rows: &[Row]) {
    eprintln!(
        "{:<40} {:>9} {:>9} {:>10} {:>10} {:>8}  failures",
        "parameters", "clean", "of", "search s", "fast s", "guarded"
    );
    for r in rows {
        let name: Vec<_> = r.params.iter().map(|(n, v)| format!("{n}={v}")).collect();
        let s = &r.summary;
        let kinds: Vec<_> = s.failures.iter().map(|(k, n)| format!("{k} {n}")).collect();
        eprintln!(
            "{:<40} {:>9} {:>9} {:>10} {:>10} {:>8}  {}",
            name.join(" "),
            s.clean,
            s.solvable,
            s.mean_search_s.map_or("-".into(), |t| format!("{t:.2}")),
            s.mean_fast_s.map_or("-".into(), |t| format!("{t:.2}")),
            s.guarded,
            kinds.join(", ")
        );
    }
}
