//! Every algorithm over many mazes: per-maze rows and summaries (the
//! thesis' tables 3.5–3.7 and more).

use firmware_core::{Outcome, Strategy};
use rayon::prelude::*;

use crate::grid::{self, GridReport};
use crate::mazefile::MazeFile;

/// Runs every strategy on every maze with the built-in robot and scene's
/// settings, in parallel; `tick` is called once per finished run.
pub fn run_strategies(
    mazes: &[MazeFile],
    strategies: &[Strategy],
    tick: impl Fn() + Sync,
) -> Vec<Result<GridReport, grid::GridError>> {
    let jobs: Vec<(&MazeFile, Strategy)> = mazes
        .iter()
        .flat_map(|m| strategies.iter().map(move |&s| (m, s)))
        .collect();
    let settings = grid::Settings::builtin();
    jobs.par_iter()
        .map(|(m, s)| {
            let r = grid::run(m, *s, &settings);
            tick();
            r
        })
        .collect()
}

/// Median, mean and 90th percentile of a sample.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Number of values.
    pub n: usize,
    /// The median (mean of the middle two for an even count).
    pub median: f64,
    /// The mean.
    pub mean: f64,
    /// The 90th percentile (nearest rank).
    pub p90: f64,
}

/// Summarises `values`; None when empty.
pub fn summarise(values: &[f64]) -> Option<Summary> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let median = if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    };
    let rank = ((0.9 * n as f64).ceil() as usize).clamp(1, n);
    Some(Summary {
        n,
        median,
        mean: v.iter().sum::<f64>() / n as f64,
        p90: v[rank - 1],
    })
}

/// The summary of one algorithm over the solved mazes.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AlgorithmSummary {
    /// The algorithm.
    pub algorithm: &'static str,
    /// Mazes run.
    pub runs: usize,
    /// Mazes solved.
    pub solved: usize,
    /// Mazes reported as "no path".
    pub no_path: usize,
    /// Solved mazes whose fewest-cell path is a true shortest path.
    pub shortest: usize,
    /// Cells walked to the goal.
    pub cells_to_goal: Option<Summary>,
    /// Cells walked in the whole search.
    pub search_cells: Option<Summary>,
    /// Fewest-cell path length.
    pub path_cells: Option<Summary>,
    /// Turns in the whole search.
    pub search_turns: Option<Summary>,
    /// Fast-run time under the cost model, s.
    pub fast_time_s: Option<Summary>,
    /// mms score.
    pub score: Option<Summary>,
}

/// Summaries per algorithm, in the order given.
pub fn summaries(reports: &[GridReport], strategies: &[Strategy]) -> Vec<AlgorithmSummary> {
    strategies
        .iter()
        .map(|s| {
            let rs: Vec<&GridReport> = reports.iter().filter(|r| r.algorithm == s.name()).collect();
            let solved: Vec<&GridReport> = rs
                .iter()
                .copied()
                .filter(|r| r.outcome == Outcome::Solved)
                .collect();
            let col = |f: &dyn Fn(&GridReport) -> Option<f64>| {
                summarise(&solved.iter().filter_map(|r| f(r)).collect::<Vec<_>>())
            };
            AlgorithmSummary {
                algorithm: s.name(),
                runs: rs.len(),
                solved: solved.len(),
                no_path: rs.iter().filter(|r| r.outcome == Outcome::NoPath).count(),
                shortest: solved.iter().filter(|r| r.is_shortest).count(),
                cells_to_goal: col(&|r| r.cells_to_goal.map(f64::from)),
                search_cells: col(&|r| Some(r.search_cells as f64)),
                path_cells: col(&|r| r.fewest.as_ref().map(|p| p.cells as f64)),
                search_turns: col(&|r| Some(r.search_turns as f64)),
                fast_time_s: col(&|r| r.timed.as_ref().map(|p| p.time_s)),
                score: col(&|r| Some(r.score)),
            }
        })
        .collect()
}
