//! `mousetwin solve`: the grid twin on one maze.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use firmware_core::{Outcome, Strategy};
use mousetwin::grid;
use mousetwin::mazefile;

use super::{LogArgs, Logs, load_maze, parse_strategy};

/// Run the grid twin on one maze: counts, then the maze with the path.
#[derive(clap::Args)]
pub struct Solve {
    /// Maze file (default: the project's embedded default maze).
    maze: Option<PathBuf>,
    /// Search strategy: dfs, bfs, flood-frl, flood-centripetal, optimal.
    #[arg(long, short, default_value = "optimal", value_parser = parse_strategy)]
    algorithm: Strategy,
    #[command(flatten)]
    logs: LogArgs,
}

impl Solve {
    /// Runs the command.
    pub fn run(self) -> Result<ExitCode> {
        let file = load_maze(self.maze.as_deref())?;
        let mut logs = Logs::open(&self.logs)?;
        let r = grid::run_logged(
            &file,
            self.algorithm,
            &grid::Settings::builtin(),
            &mut logs.recorders(),
        )?;
        logs.finish()?;
        println!("maze: {}  algorithm: {}", r.maze, r.algorithm);
        println!("outcome: {}", r.outcome.name());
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
        print!("{}", mazefile::draw_path(&file, &path));
        Ok(if r.outcome == Outcome::Stuck {
            ExitCode::FAILURE
        } else {
            ExitCode::SUCCESS
        })
    }
}
