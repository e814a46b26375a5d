//! `mousetwin report`: pictures of a batch from its JSON lines.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use mousetwin::study::report;

/// Pictures of a batch (SVG): times, failures, the failed mazes.
///
/// From the JSON lines `mousetwin batch --output` wrote: histograms of the
/// clean mazes' search and fast-run times, the failures by kind, and up to
/// eight failed mazes drawn small, each with a red ring where its run
/// ended.
#[derive(clap::Args)]
pub struct Report {
    /// The batch's JSON lines.
    runs: PathBuf,
    /// The SVG file to write.
    #[arg(long, value_name = "FILE.svg")]
    svg: PathBuf,
}

impl Report {
    /// Runs the command.
    pub fn run(self) -> Result<ExitCode> {
        let runs = report::read(&self.runs)?;
        report::draw(&self.svg, &runs)?;
        let failed = runs
            .iter()
            .filter(|r| r.solvable == Some(true) && !r.clean)
            .count();
        eprintln!(
            "{}: {} mazes, {failed} failed; picture: {}",
            self.runs.display(),
            runs.len(),
            self.svg.display()
        );
        Ok(ExitCode::SUCCESS)
    }
}
