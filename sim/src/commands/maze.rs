//! `mousetwin maze`: generate, validate and convert maze files.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Subcommand;
use mousetwin::maze::{generate, rules};
use mousetwin::mazefile::{self, Format};

use super::write_out;

/// Generate, validate and convert maze files.
#[derive(clap::Args)]
pub struct MazeCmd {
    #[command(subcommand)]
    command: MazeCommand,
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

impl MazeCmd {
    /// Runs the command: `validate --strict` exits non-zero when a rule is
    /// broken.
    pub fn run(self) -> Result<ExitCode> {
        match self.command {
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
                    for check in rules::validate(&file) {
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
}
