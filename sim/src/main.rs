//! The `mousetwin` command line.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand, ValueEnum};
use firmware_core::{Outcome, Strategy};
use indicatif::{ProgressBar, ProgressStyle};
use mousetwin::compare::{self, Summary};
use mousetwin::grid::{self, GridReport};
use mousetwin::mazefile::{self, Format, MazeFile};
use mousetwin::mcap_log::McapLog;
use mousetwin::record::Recorder;
use mousetwin::rerun_log::{RerunLog, Sink};
use mousetwin::robot::Robot;
use mousetwin::{GRID_LIMITS, batch, checks, generate, picture, scene, sweep, twin, validate};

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

/// Where a run is recorded.
#[derive(clap::Args, Default)]
struct LogArgs {
    /// Record the run to this MCAP file (Foxglove schemas; open it in
    /// Foxglove or `rerun FILE.mcap`).
    #[arg(long, value_name = "FILE")]
    mcap: Option<PathBuf>,
    /// Record the run to this Rerun file (`rerun FILE.rrd`).
    #[arg(long, value_name = "FILE.rrd")]
    rerun: Option<PathBuf>,
    /// Start a Rerun viewer (`rerun` on the PATH) and stream the run to it.
    #[arg(long)]
    spawn: bool,
    /// Stream the run to a Rerun viewer already running at this gRPC URL
    /// (e.g. rerun+http://127.0.0.1:9876/proxy).
    #[arg(long, value_name = "URL")]
    connect: Option<String>,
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
        #[command(flatten)]
        logs: LogArgs,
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
    /// The whole competition in the physics twin: search run, fast runs.
    Run {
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
        #[command(flatten)]
        logs: LogArgs,
        /// Draw the maze, the walls the firmware knew at the end and the
        /// path driven to this SVG file.
        #[arg(long, value_name = "FILE.svg")]
        picture: Option<PathBuf>,
    },
    /// Physics runs over many mazes in parallel: one JSON line per maze
    /// (to standard output or --output), a progress bar and a summary (on
    /// standard error). A maze that fails is recorded and the batch goes on.
    Batch {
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
        shard: Option<batch::Shard>,
        /// Write the JSON lines to this file instead of standard output.
        #[arg(long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
    /// A scene over the cross product of parameter values, each
    /// combination on the scene's maze or on --mazes: the batch's JSON
    /// lines with the values, a summary per combination, and a plot.
    Sweep {
        /// Scene file (default: the built-in scene).
        scene: Option<PathBuf>,
        /// A parameter and its values, as the RON files name it, e.g.
        /// robot.fast_top_speed=600,800,1000 or scene.seed=1,2,3; repeat
        /// for a cross product.
        #[arg(long = "set", required = true, value_name = "NAME=V1,V2,...")]
        set: Vec<sweep::Param>,
        /// Run every combination on these maze files or folders instead
        /// of the scene's maze.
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
    },
    /// Check a robot's physics against first principles (turn radius,
    /// lateral and longitudinal slip, lost steps).
    Validate {
        /// Robot file (default: the built-in thesis-stepper robot).
        robot: Option<PathBuf>,
        /// Print the results as JSON.
        #[arg(long)]
        json: bool,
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
        /// Output format: mazefiles, kerikun, map or num (default: from the
        /// output extension, else mazefiles).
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
    // Output piped into `head` and the like ends the program quietly, as
    // for any Unix tool, instead of panicking on the closed pipe.
    // SAFETY: setting a signal's disposition to the default at start-up,
    // before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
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
        Command::Solve {
            maze,
            algorithm,
            logs,
        } => solve(&load(maze.as_deref())?, algorithm, &logs),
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
        Command::Run {
            scene,
            headless,
            maze,
            json,
            trace,
            logs,
            picture,
        } => {
            if headless && (logs.spawn || logs.connect.is_some()) {
                bail!("--headless runs without a viewer: drop --spawn/--connect, or --headless");
            }
            run_cmd(
                &load_scene(scene.as_deref(), maze.as_deref())?,
                json,
                trace,
                &logs,
                picture.as_deref(),
            )
        }
        Command::Sweep {
            scene,
            set,
            mazes,
            jobs,
            output,
            plot,
            plot_x,
        } => sweep_cmd(
            &load_scene(scene.as_deref(), None)?,
            &set,
            &mazes,
            jobs,
            output.as_deref(),
            plot.as_deref()
                .map(|p| (p, plot_x.unwrap_or_else(|| set[0].name.clone()))),
        ),
        Command::Validate { robot, json } => validate_cmd(robot.as_deref(), json),
        Command::Bench {
            command: BenchCommand::Realtime { scene, repeat },
        } => bench_realtime(&load_scene(scene.as_deref(), None)?, repeat),
        Command::Batch {
            paths,
            scene,
            jobs,
            shard,
            output,
        } => batch_cmd(
            &paths,
            &load_scene(scene.as_deref(), None)?,
            jobs,
            shard,
            output.as_deref(),
        ),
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

/// The logs a command's flags ask for.
struct Logs {
    mcap: Option<McapLog>,
    rerun: Option<RerunLog>,
}

impl Logs {
    fn open(args: &LogArgs) -> Result<Logs> {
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

    fn recorders(&mut self) -> Vec<&mut dyn Recorder> {
        let mut out: Vec<&mut dyn Recorder> = Vec::new();
        if let Some(m) = self.mcap.as_mut() {
            out.push(m);
        }
        if let Some(r) = self.rerun.as_mut() {
            out.push(r);
        }
        out
    }

    fn finish(&mut self) -> Result<()> {
        for r in self.recorders() {
            r.finish()?;
        }
        Ok(())
    }
}

fn solve(file: &MazeFile, algorithm: Strategy, logs: &LogArgs) -> Result<ExitCode> {
    let mut logs = Logs::open(logs)?;
    let r = grid::run_logged(file, algorithm, &GRID_LIMITS, &mut logs.recorders())?;
    logs.finish()?;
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

fn load_scene(path: Option<&Path>, maze: Option<&Path>) -> Result<scene::Loaded> {
    let mut loaded = match path {
        Some(p) => scene::load(p)?,
        None => scene::builtin(),
    };
    if let Some(m) = maze {
        loaded.maze = mazefile::read(m)?;
    }
    Ok(loaded)
}

/// Set by Ctrl-C while a logged run goes on: the run ends and its logs are
/// finished, so the files stay valid.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

fn run_cmd(
    loaded: &scene::Loaded,
    json: bool,
    trace: bool,
    logs: &LogArgs,
    picture: Option<&Path>,
) -> Result<ExitCode> {
    let mut logs = Logs::open(logs)?;
    let recorders = logs.recorders();
    if !recorders.is_empty() {
        ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::Relaxed))
            .context("installing the Ctrl-C handler")?;
    }
    let r = twin::run_with(
        loaded,
        twin::Options {
            trace,
            recorders,
            stop: Some(&INTERRUPTED),
        },
    )?;
    logs.finish()?;
    if let Some(p) = picture {
        picture::draw(p, &loaded.maze, &r)?;
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        print_twin(&r);
    }
    Ok(if r.ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

fn print_twin(r: &twin::TwinReport) {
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

fn validate_cmd(path: Option<&Path>, json: bool) -> Result<ExitCode> {
    let robot = match path {
        Some(p) => Robot::read(p)?,
        None => scene::builtin().robot,
    };
    let v = checks::validate(&robot);
    let failures = v.failures();
    if json {
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("robot: {}", robot.name);
        println!(
            "1. turn radius (axle midpoint), kinematic R = (b/2)(vR+vL)/(vR-vL), b = {} mm",
            robot.track_mm
        );
        println!(
            "   {:>14} {:>12} {:>10} {:>8} {:>8} {:>12}",
            "wheels cm/s", "kinematic m", "twin m", "diff", "v²/R/μg", "thesis m"
        );
        for c in &v.circles {
            println!(
                "   {:>14} {:>12.4} {:>10.4} {:>+7.2}% {:>8.3} {:>12}",
                format!(
                    "({:.0}, {:.0})",
                    c.wheels_m_s.0 * 100.0,
                    c.wheels_m_s.1 * 100.0
                ),
                c.kinematic_m,
                c.twin_m,
                c.error * 100.0,
                c.lateral_mu_g,
                c.thesis_m.map_or("-".into(), |r| format!("{r:.3}"))
            );
        }
        println!(
            "2. lateral slip on a {:.2} m circle began at {:.3} μ·g (tyre model: {:.3}, the wheels' share of the weight)",
            v.lateral.radius_m, v.lateral.onset_mu_g, v.lateral.predicted_mu_g
        );
        for l in &v.launches {
            println!(
                "3. launch at {:.2} μ·g: body {:.3} μ·g, tyres slid {:.1} mm (longest slide {:.0} ms): {}",
                l.commanded_mu_g,
                l.body_mu_g,
                l.slid_m * 1000.0,
                l.longest_slide_s * 1000.0,
                if l.slipped { "wheels spin" } else { "no slip" }
            );
        }
        for s in &v.step_trains {
            println!("4. {}: {} steps lost", s.name, s.lost_steps);
        }
        println!(
            "turn calibration: a search-speed arc ends {:.1} mm outside and {:.1} mm behind its kinematic end, {:.2}° short (robot file: turn_inset_mm {}, turn_lag_mm {})",
            v.arc.outside_mm,
            v.arc.behind_mm,
            v.arc.under_deg,
            robot.firmware.turn_inset_mm,
            robot.firmware.turn_lag_mm
        );
        for f in &failures {
            println!("FAILED: {f}");
        }
        if failures.is_empty() {
            println!("result: ok");
        }
    }
    Ok(if failures.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

fn bench_realtime(loaded: &scene::Loaded, repeat: usize) -> Result<ExitCode> {
    let dir = std::env::temp_dir().join(format!("mousetwin-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let result = mousetwin::bench::realtime(loaded, &dir, repeat);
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

/// JSON lines to a file or standard output, one writer for many threads.
fn line_writer(output: Option<&Path>) -> Result<std::sync::Mutex<Box<dyn std::io::Write + Send>>> {
    let out: Box<dyn std::io::Write + Send> = match output {
        Some(p) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(p).with_context(|| format!("{}: cannot create", p.display()))?,
        )),
        None => Box::new(std::io::stdout()),
    };
    Ok(std::sync::Mutex::new(out))
}

fn write_line(
    out: &std::sync::Mutex<Box<dyn std::io::Write + Send>>,
    line: &impl serde::Serialize,
) {
    if let Ok(json) = serde_json::to_string(line) {
        let mut out = out.lock().unwrap_or_else(|e| e.into_inner());
        // A closed pipe ends the output, not the runs.
        let _ = writeln!(out, "{json}").and_then(|()| out.flush());
    }
}

fn pool(jobs: Option<usize>) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .context("starting the worker threads")
}

/// Runs `run` on every item on `pool`'s threads, writing each result as a
/// JSON line as it ends, with a progress bar; the results in item order
/// and the wall time.
fn run_all<T: Sync, L: serde::Serialize + Send>(
    pool: &rayon::ThreadPool,
    items: &[T],
    out: &std::sync::Mutex<Box<dyn std::io::Write + Send>>,
    run: impl Fn(&T) -> L + Sync,
) -> (Vec<L>, f64) {
    use rayon::prelude::*;
    let bar = progress(items.len());
    let t0 = Instant::now();
    let lines = pool.install(|| {
        items
            .par_iter()
            .map(|item| {
                let line = run(item);
                write_line(out, &line);
                bar.inc(1);
                line
            })
            .collect()
    });
    bar.finish_and_clear();
    (lines, t0.elapsed().as_secs_f64())
}

fn sweep_cmd(
    base: &scene::Loaded,
    params: &[sweep::Param],
    mazes: &[PathBuf],
    jobs: Option<usize>,
    output: Option<&Path>,
    plot: Option<(&Path, String)>,
) -> Result<ExitCode> {
    let combos = sweep::combinations(params);
    // Every combination must make a valid robot and scene before any runs.
    for c in &combos {
        sweep::apply(base, c).map_err(anyhow::Error::msg)?;
    }
    let files: Vec<Option<PathBuf>> = if mazes.is_empty() {
        vec![None]
    } else {
        compare::maze_paths(mazes)
            .context("listing maze files")?
            .into_iter()
            .map(Some)
            .collect()
    };
    let jobs_list: Vec<_> = combos
        .iter()
        .flat_map(|c| files.iter().map(move |f| (c, f)))
        .collect();
    let out = line_writer(output)?;
    let pool = pool(jobs)?;
    let (lines, wall) = run_all(&pool, &jobs_list, &out, |(combo, maze)| {
        sweep::run_one(base, combo, maze.as_deref())
    });
    let rows = sweep::rows(&combos, &lines);
    eprintln!(
        "{:<40} {:>9} {:>9} {:>10} {:>10}  failures",
        "parameters", "clean", "of", "search s", "fast s"
    );
    for r in &rows {
        let name: Vec<_> = r.params.iter().map(|(n, v)| format!("{n}={v}")).collect();
        let s = &r.summary;
        let kinds: Vec<_> = s.failures.iter().map(|(k, n)| format!("{k} {n}")).collect();
        eprintln!(
            "{:<40} {:>9} {:>9} {:>10} {:>10}  {}",
            name.join(" "),
            s.clean,
            s.solvable,
            s.mean_search_s.map_or("-".into(), |t| format!("{t:.2}")),
            s.mean_fast_s.map_or("-".into(), |t| format!("{t:.2}")),
            kinds.join(", ")
        );
    }
    let simulated: f64 = lines.iter().map(|l| l.line.maze_time_s).sum();
    eprintln!(
        "{} runs, {simulated:.0} s simulated in {wall:.1} s wall time on {} threads",
        lines.len(),
        pool.current_num_threads()
    );
    if let Some((path, x)) = plot {
        sweep::plot(path, &x, &rows)?;
        eprintln!("plot: {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn batch_cmd(
    paths: &[PathBuf],
    base: &scene::Loaded,
    jobs: Option<usize>,
    shard: Option<batch::Shard>,
    output: Option<&Path>,
) -> Result<ExitCode> {
    let mut files = compare::maze_paths(paths).context("listing maze files")?;
    if files.is_empty() {
        bail!("no maze files (.txt, .maze, .map, .num) under the given paths");
    }
    if let Some(s) = shard {
        files = s.take(files);
    }
    let out = line_writer(output)?;
    let pool = pool(jobs)?;
    let (lines, wall) = run_all(&pool, &files, &out, |path| batch::run_one(base, path));
    let s = batch::Summary::of(&lines);
    let threads = pool.current_num_threads();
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
    eprintln!(
        "{:.0} s simulated in {:.1} s wall time on {threads} threads ({:.0}× real time)",
        s.simulated_s,
        wall,
        s.simulated_s / wall.max(1e-9)
    );
    Ok(if s.errors == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
