//! `mousetwin compare`: every algorithm over maze files and folders.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use clap::ValueEnum;
use firmware_core::{Outcome, Strategy};
use mousetwin::grid::GridReport;
use mousetwin::study::compare::{self, Summary};

use super::{parse_strategy, progress, read_mazes};

/// Every algorithm over maze files and folders, per maze and summarised.
#[derive(clap::Args)]
pub struct Compare {
    /// Maze files or folders (read recursively).
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// Comma-separated strategies (default: all).
    #[arg(long, value_delimiter = ',', value_parser = parse_strategy)]
    algorithms: Vec<Strategy>,
    /// Output format.
    #[arg(long, default_value = "table")]
    format: OutputFormat,
}

/// How `compare` prints its results.
#[derive(Clone, Copy, ValueEnum)]
enum OutputFormat {
    Table,
    Csv,
    Json,
}

impl Compare {
    /// Runs the command: exits non-zero if a file could not be read or a
    /// run failed, after reporting every other maze.
    pub fn run(self) -> Result<ExitCode> {
        let algorithms = if self.algorithms.is_empty() {
            Strategy::ALL.to_vec()
        } else {
            self.algorithms
        };
        let (mazes, mut failed) = read_mazes(&self.paths)?;
        let bar = progress(mazes.len() * algorithms.len());
        let results = compare::run_strategies(&mazes, &algorithms, || bar.inc(1));
        bar.finish_and_clear();
        let mut reports = Vec::new();
        for r in results {
            match r {
                Ok(r) => reports.push(r),
                Err(e) => {
                    eprintln!("failed: {e}");
                    failed += 1;
                }
            }
        }
        let summaries = compare::summaries(&reports, &algorithms);
        match self.format {
            OutputFormat::Json => {
                let doc = serde_json::json!({ "runs": reports, "summary": summaries });
                println!("{}", serde_json::to_string_pretty(&doc)?);
            }
            OutputFormat::Csv => print_csv(&reports),
            OutputFormat::Table => print_table(&reports, &summaries),
        }
        Ok(if failed > 0 {
            ExitCode::FAILURE
        } else {
            ExitCode::SUCCESS
        })
    }
}

/// One row per run, with a header.
fn print_csv(reports: &[GridReport]) {
    println!(
        "maze,algorithm,outcome,cells_to_goal,search_cells,search_turns,path_cells,path_turns,true_shortest,is_shortest,fast_cells,fast_turns,fast_time_s,score"
    );
    for r in reports {
        let f = r.fewest.as_ref();
        let t = r.timed.as_ref();
        println!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{:.1}",
            csv_field(&r.maze),
            r.algorithm,
            r.outcome.name(),
            opt(r.cells_to_goal),
            r.search_cells,
            r.search_turns,
            opt(f.map(|p| p.cells)),
            opt(f.map(|p| p.turns)),
            opt(r.true_shortest),
            r.is_shortest,
            opt(t.map(|p| p.cells)),
            opt(t.map(|p| p.turns)),
            t.map_or(String::new(), |p| format!("{:.3}", p.time_s)),
            r.score
        );
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

fn print_table(reports: &[GridReport], summaries: &[compare::AlgorithmSummary]) {
    println!(
        "{:<40} {:<18} {:>8} {:>7} {:>7} {:>6} {:>6} {:>6} {:>8}",
        "maze", "algorithm", "outcome", "to-goal", "search", "turns", "path", "best", "shortest"
    );
    for r in reports {
        let name = Path::new(&r.maze)
            .file_name()
            .map_or(r.maze.clone(), |n| n.to_string_lossy().into_owned());
        println!(
            "{:<40} {:<18} {:>8} {:>7} {:>7} {:>6} {:>6} {:>6} {:>8}",
            name,
            r.algorithm,
            r.outcome.name(),
            opt(r.cells_to_goal),
            r.search_cells,
            r.search_turns,
            opt(r.fewest.as_ref().map(|p| p.cells)),
            opt(r.true_shortest),
            if r.outcome != Outcome::Solved {
                "-"
            } else if r.is_shortest {
                "yes"
            } else {
                "no"
            },
        );
    }
    println!();
    println!("summary over solved mazes: median / mean / p90");
    println!(
        "{:<18} {:>6} {:>7} {:>8} {:>9} {:>20} {:>20} {:>20} {:>20}",
        "algorithm",
        "solved",
        "no-path",
        "shortest",
        "",
        "cells to goal",
        "whole search",
        "path cells",
        "search turns"
    );
    let fmt = |s: &Option<Summary>| {
        s.map_or("-".to_string(), |s| {
            format!("{:.0} / {:.1} / {:.0}", s.median, s.mean, s.p90)
        })
    };
    for s in summaries {
        println!(
            "{:<18} {:>6} {:>7} {:>8} {:>8.1}% {:>20} {:>20} {:>20} {:>20}",
            s.algorithm,
            s.solved,
            s.no_path,
            s.shortest,
            if s.solved > 0 {
                100.0 * s.shortest as f64 / s.solved as f64
            } else {
                0.0
            },
            fmt(&s.cells_to_goal),
            fmt(&s.search_cells),
            fmt(&s.path_cells),
            fmt(&s.search_turns),
        );
    }
}
