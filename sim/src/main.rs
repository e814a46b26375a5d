//! The `mousetwin` command line.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand, ValueEnum};
use firmware_core::{Outcome, Strategy};
use indicatif::{ProgressBar, ProgressStyle};
use mousetwin::compare::{self, Summary};
use mousetwin::grid::{self, GridReport};
use mousetwin::mazefile::{self, Format, MazeFile};
use mousetwin::{GRID_LIMITS, generate, validate};

/// The project's default maze, made by `mousetwin maze generate --seed 2013`.
const DEFAULT_MAZE: &str = include_str!("../../scenes/mazes/twin-2013.txt");
const DEFAULT_MAZE_NAME: &str = "scenes/mazes/twin-2013.txt (embedded)";

#[derive(Parser)]
#[command(
    name = "mousetwin",
    version,
    about = "Digital twin of a stepper-motor micromouse"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the grid twin on one maze: counts, then the maze with the path.
    Solve {
        /// Maze file (default: the project's embedded default maze).
        maze: Option<PathBuf>,
        /// Search strategy: dfs, bfs, flood-frl, flood-centripetal, optimal.
        #[arg(long, short, default_value = "optimal", value_parser = parse_strategy)]
        algorithm: Strategy,
    },
    /// Every algorithm over maze files and folders, per maze and summarised.
    Compare {
        /// Maze files or folders (read recursively).
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Comma-separated strategies (default: all).
        #[arg(long, value_delimiter = ',', value_parser = parse_strategy)]
        algorithms: Vec<Strategy>,
        /// Output format.
        #[arg(long, default_value = "table")]
        format: OutputFormat,
    },
    /// Generate, validate and convert maze files.
    Maze {
        #[command(subcommand)]
        command: MazeCommand,
    },
    /// Benchmarks (host time; reported, never asserted).
    Bench {
        #[command(subcommand)]
        command: BenchCommand,
    },
}

#[derive(Subcommand)]
enum MazeCommand {
    /// Make a legal maze from a seed and print it (mazefiles text).
    Generate {
        /// Width in cells.
        #[arg(long, default_value_t = 16)]
        width: usize,
        /// Height in cells.
        #[arg(long, default_value_t = 16)]
        height: usize,
        /// Random seed: the same seed gives the same maze.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Extra openings that make loops.
        #[arg(long, default_value_t = 24)]
        loops: usize,
        /// Write to this file instead of standard output.
        #[arg(long, short)]
        output: Option<PathBuf>,
    },
    /// Check the rules of a legal classic maze (broken rules are warnings).
    Validate {
        /// Maze files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Exit non-zero when a rule is broken.
        #[arg(long)]
        strict: bool,
    },
    /// Convert a maze file to another format.
    Convert {
        /// Input maze file (format from its extension, else sniffed).
        input: PathBuf,
        /// Output file (standard output when absent).
        output: Option<PathBuf>,
        /// Output format (default: from the output extension, else mazefiles).
        #[arg(long)]
        to: Option<Format>,
    },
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
}

#[derive(Clone, Copy, ValueEnum)]
enum OutputFormat {
    Table,
    Csv,
    Json,
}

fn parse_strategy(s: &str) -> Result<Strategy, String> {
    Strategy::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = Strategy::ALL.iter().map(|s| s.name()).collect();
        format!(
            "unknown algorithm '{s}'; expected one of {}",
            names.join(", ")
        )
    })
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn load(path: Option<&Path>) -> Result<MazeFile> {
    match path {
        Some(p) => Ok(mazefile::read(p)?),
        None => Ok(mazefile::parse(
            DEFAULT_MAZE,
            DEFAULT_MAZE_NAME,
            Format::Mazefiles,
        )?),
    }
}

fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Solve { maze, algorithm } => solve(&load(maze.as_deref())?, algorithm),
        Command::Compare {
            paths,
            algorithms,
            format,
        } => {
            let algorithms = if algorithms.is_empty() {
                Strategy::ALL.to_vec()
            } else {
                algorithms
            };
            compare_cmd(&paths, &algorithms, format)
        }
        Command::Maze { command } => maze_cmd(command),
        Command::Bench {
            command:
                BenchCommand::Search {
                    paths,
                    algorithm,
                    repeat,
                },
        } => bench_search(&paths, algorithm, repeat.max(1)),
    }
}

fn solve(file: &MazeFile, algorithm: Strategy) -> Result<ExitCode> {
    let r = grid::run(file, algorithm, &GRID_LIMITS)?;
    println!("maze: {}  algorithm: {}", r.maze, r.algorithm);
    println!("outcome: {}", grid::outcome_str(r.outcome));
    match r.cells_to_goal {
        Some(c) => println!("cells walked to the goal: {c}"),
        None => println!("cells walked to the goal: - (goal not reached)"),
    }
    println!("cells walked in the whole search: {}", r.search_cells);
    println!("turns in the whole search: {}", r.search_turns);
    if let Some(f) = &r.fewest {
        println!(
            "fewest-cell path: {} cells, {} turns, {:.2} s (true shortest: {}{})",
            f.cells,
            f.turns,
            f.time_s,
            r.true_shortest.map_or("-".into(), |t| t.to_string()),
            if r.is_shortest {
                ", proven"
            } else {
                ", NOT shortest"
            }
        );
    }
    if let Some(t) = &r.timed {
        println!(
            "least-time path (fast run): {} cells, {} turns, {:.2} s",
            t.cells, t.turns, t.time_s
        );
    }
    println!("mms score: {:.1}", r.score);
    let path = r.timed.as_ref().map(|t| t.path.clone()).unwrap_or_default();
    print!("{}", mazefile::draw_path(file, &path));
    Ok(if r.outcome == Outcome::Stuck {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

fn progress(len: usize) -> ProgressBar {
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

fn read_mazes(paths: &[PathBuf]) -> Result<(Vec<MazeFile>, usize)> {
    let files = compare::maze_paths(paths).context("listing maze files")?;
    if files.is_empty() {
        bail!("no maze files (.txt, .maze, .map, .num) under the given paths");
    }
    let mut mazes = Vec::new();
    let mut failed = 0;
    for r in compare::read_all(&files) {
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

fn compare_cmd(
    paths: &[PathBuf],
    algorithms: &[Strategy],
    format: OutputFormat,
) -> Result<ExitCode> {
    let (mazes, mut failed) = read_mazes(paths)?;
    let bar = progress(mazes.len() * algorithms.len());
    let results = compare::run_all(&mazes, algorithms, || bar.inc(1));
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
    let summaries = compare::summaries(&reports, algorithms);
    match format {
        OutputFormat::Json => {
            let doc = serde_json::json!({ "runs": reports, "summary": summaries });
            println!("{}", serde_json::to_string_pretty(&doc)?);
        }
        OutputFormat::Csv => {
            println!(
                "maze,algorithm,outcome,cells_to_goal,search_cells,search_turns,path_cells,path_turns,true_shortest,is_shortest,fast_cells,fast_turns,fast_time_s,score"
            );
            for r in &reports {
                let f = r.fewest.as_ref();
                let t = r.timed.as_ref();
                println!(
                    "{},{},{},{},{},{},{},{},{},{},{},{},{},{:.1}",
                    csv_field(&r.maze),
                    r.algorithm,
                    grid::outcome_str(r.outcome),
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
        OutputFormat::Table => print_table(&reports, &summaries),
    }
    Ok(if failed > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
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
            grid::outcome_str(r.outcome),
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

fn maze_cmd(command: MazeCommand) -> Result<ExitCode> {
    match command {
        MazeCommand::Generate {
            width,
            height,
            seed,
            loops,
            output,
        } => {
            let file =
                generate::generate(width, height, seed, loops).map_err(anyhow::Error::msg)?;
            let text = mazefile::to_mazefiles(&file).map_err(anyhow::Error::msg)?;
            write_out(output.as_deref(), &text)?;
        }
        MazeCommand::Validate { files, strict } => {
            let mut broken = 0;
            for path in files {
                let file = mazefile::read(&path)?;
                println!("{}:", path.display());
                for check in validate::validate(&file) {
                    let mark = if check.ok { "ok  " } else { "warn" };
                    broken += usize::from(!check.ok);
                    println!("  {mark} {:<28} {}", check.rule, check.detail);
                }
            }
            if strict && broken > 0 {
                return Ok(ExitCode::FAILURE);
            }
        }
        MazeCommand::Convert { input, output, to } => {
            let file = mazefile::read(&input)?;
            let to = to
                .or_else(|| output.as_deref().and_then(Format::from_path))
                .unwrap_or(Format::Mazefiles);
            let text = match to {
                Format::Mazefiles => mazefile::to_mazefiles(&file),
                Format::Kerikun => mazefile::to_kerikun(&file),
                other => Err(format!(
                    "writing {other:?} is not supported; write mazefiles or kerikun"
                )),
            }
            .map_err(|e| anyhow::anyhow!("{}: {e}", input.display()))?;
            write_out(output.as_deref(), &text)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn write_out(path: Option<&Path>, text: &str) -> Result<()> {
    match path {
        Some(p) => std::fs::write(p, text).with_context(|| format!("writing {}", p.display())),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

fn bench_search(paths: &[PathBuf], algorithm: Strategy, repeat: usize) -> Result<ExitCode> {
    let (mazes, _) = read_mazes(paths)?;
    let bar = progress(mazes.len());
    let mut per_search = Vec::new();
    for m in &mazes {
        let mut times = Vec::new();
        for _ in 0..repeat {
            let t = Instant::now();
            let r = grid::run(m, algorithm, &GRID_LIMITS);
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
        "kerikun11 MazeLib reference: 24 ms per search on this machine; ratio MazeLib / mousetwin = {:.1}x",
        24.0 / s.median
    );
    Ok(ExitCode::SUCCESS)
}
