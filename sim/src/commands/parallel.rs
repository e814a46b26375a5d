//! Many runs on a pool of threads: each result written as a JSON line the
//! moment it ends, a progress bar, and Ctrl-C honoured (no new run begins,
//! runs under way end early and are left out, every finished line stays
//! whole).

use std::io::Write;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{Context, Result};
use rayon::prelude::*;

use super::progress;

/// JSON lines to a file or standard output, one writer for many threads.
/// JSON lines to a file or standard output, one writer for many threads.
pub type Lines = Mutex<Box<dyn Write + Send>>;

/// The writer of `output`, or of standard output.
pub fn line_writer(output: Option<&Path>) -> Result<Lines> {
    let out: Box<dyn Write + Send> = match output {
        Some(p) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(p).with_context(|| format!("{}: cannot create", p.display()))?,
        )),
        None => Box::new(std::io::stdout()),
    };
    Ok(Mutex::new(out))
}

/// Writes `line` as one JSON line, whole, and flushes it.
pub fn write_line(out: &Lines, line: &impl serde::Serialize) {
    if let Ok(json) = serde_json::to_string(line) {
        let mut out = out.lock().unwrap_or_else(|e| e.into_inner());
        // A closed pipe ends the output, not the runs.
        let _ = writeln!(out, "{json}").and_then(|()| out.flush());
    }
}

/// A pool of `jobs` threads (default: one per core).
pub fn pool(jobs: Option<usize>) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .context("starting the worker threads")
}

/// What [`run_all`] finished.
pub struct Finished<L> {
    /// The results of the runs that ended, in item order.
    pub lines: Vec<L>,
    /// Wall time, s.
    pub wall_s: f64,
    /// Whether Ctrl-C cut the work short.
    pub interrupted: bool,
}

/// Runs `run` on every item on `pool`'s threads, writing each result as
/// a JSON line as it ends, with a progress bar. `run` returns None for a
/// run that `stop` (Ctrl-C) ended early; once `stop` is set no item begins.
pub fn run_all<T: Sync, L: serde::Serialize + Send>(
    pool: &rayon::ThreadPool,
    items: &[T],
    out: &Lines,
    stop: &AtomicBool,
    run: impl Fn(&T) -> Option<L> + Sync,
) -> Finished<L> {
    let bar = progress(items.len());
    let t0 = Instant::now();
    let lines: Vec<Option<L>> = pool.install(|| {
        items
            .par_iter()
            .map(|item| {
                if stop.load(Ordering::Relaxed) {
                    return None;
                }
                let line = run(item)?;
                write_line(out, &line);
                bar.inc(1);
                Some(line)
            })
            .collect()
    });
    bar.finish_and_clear();
    Finished {
        lines: lines.into_iter().flatten().collect(),
        wall_s: t0.elapsed().as_secs_f64(),
        interrupted: stop.load(Ordering::Relaxed),
    }
}
