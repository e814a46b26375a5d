//! The `mousetwin` command line: the [`Cli`] and one match; each
//! subcommand lives in `commands/`.

mod commands;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use commands::{batch, bench, compare, maze, mms, report, run, solve, sweep, validate};

/// Digital twin of a stepper-motor micromouse.
#[derive(Parser)]
#[command(name = "mousetwin", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    Solve(solve::Solve),
    Compare(compare::Compare),
    Run(run::Run),
    Batch(batch::Batch),
    Sweep(sweep::Sweep),
    Report(report::Report),
    Validate(validate::Validate),
    Maze(maze::MazeCmd),
    Bench(bench::Bench),
    Mms(mms::Mms),
    MmsMouse(mms::MmsMouse),
}

fn main() -> ExitCode {
    // Output piped into `head` and the like ends the program quietly, as
    // for any Unix tool, instead of panicking on the closed pipe.
    // SAFETY: setting a signal's disposition to the default at start-up,
    // before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let result = match Cli::parse().command {
        Command::Solve(c) => c.run(),
        Command::Compare(c) => c.run(),
        Command::Run(c) => c.run(),
        Command::Batch(c) => c.run(),
        Command::Sweep(c) => c.run(),
        Command::Report(c) => c.run(),
        Command::Validate(c) => c.run(),
        Command::Maze(c) => c.run(),
        Command::Bench(c) => c.run(),
        Command::Mms(c) => c.run(),
        Command::MmsMouse(c) => c.run(),
    };
    result.unwrap_or_else(|e| {
        eprintln!("error: {e:#}");
        ExitCode::FAILURE
    })
}
