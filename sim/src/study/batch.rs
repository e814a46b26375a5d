//! Physics runs over many mazes: one JSON line per maze, and a summary.
//!
//! Each maze runs the scene's competition with the maze swapped in. A maze
//! that cannot be read, or whose run fails, is recorded like any other and
//! the batch goes on. `shard` takes every N-th maze so that a cluster's
//! array jobs split the work without talking to each other.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use serde::Serialize;

use crate::mazefile;
use crate::scene::Loaded;
use crate::twin::ReceiversReport;
use crate::twin::mcu::McuReport;
use crate::twin::turns::{FastTurns, TurnReport, TurnSummary};
use crate::twin::{self, Options, RunReport, TimeSplit};

/// One shard of a batch: the mazes whose index in the sorted list is
/// `index` modulo `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard, from 0.
    pub index: usize,
    /// How many shards.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// `I/N` with 0 ≤ I < N.
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("`{s}`: expected I/N with 0 <= I < N, e.g. 0/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// The paths of this shard.
    pub fn take(&self, paths: Vec<PathBuf>) -> Vec<PathBuf> {
        paths
            .into_iter()
            .enumerate()
            .filter(|(i, _)| i % self.count == self.index)
            .map(|(_, p)| p)
            .collect()
    }
}

/// One timed run, as a batch line shows it.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct RunLine {
    /// "search" or "fast".
    pub kind: &'static str,
    /// Run time, s.
    pub time_s: f64,
    /// Cells entered.
    pub cells: u32,
    /// 90° turns.
    pub turns: u32,
    /// IEEE score, s.
    pub score_s: f64,
    /// A fast run's bound: the least time physics allows on its path, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bound_s: Option<f64>,
    /// The same at the robot's grip margin: the firmware's own envelope, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub margin_bound_s: Option<f64>,
    /// A fast run's time, its envelope's and its bound's by kind of cell.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub split: Option<TimeSplit>,
}

/// One maze's result.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Line {
    /// The maze file.
    pub path: String,
    /// The maze's name.
    pub maze: String,
    /// Whether the maze has a path from the start to the goal.
    pub solvable: Option<bool>,
    /// Whether the competition went cleanly: solved, a fast run on the
    /// plan, no wall contact, no lost step, no touch.
    pub clean: bool,
    /// Why not, if it did not (a read error, a refused maze, a crash …).
    pub failure: Option<String>,
    /// How the firmware's search ended.
    pub outcome: Option<&'static str>,
    /// The timed runs.
    pub runs: Vec<RunLine>,
    /// Best run score, s.
    pub best_score_s: Option<f64>,
    /// The last fast run's bound, s (see [`RunLine::bound_s`]).
    pub bound_s: Option<f64>,
    /// Wall contacts.
    pub contacts: u32,
    /// Steps lost.
    pub lost_steps: u64,
    /// The handler's touches.
    pub touches: u32,
    /// When the mouse was first far from where the firmware believed, s.
    pub mislocalised_s: Option<f64>,
    /// Largest tyre slip speed, m/s.
    pub peak_slip_m_s: f64,
    /// Largest lateral acceleration over μ·g.
    pub peak_lateral_mu_g: f64,
    /// Simulated time, s.
    pub maze_time_s: f64,
    /// How the main loop kept up with the motors: its longest pass, the
    /// smallest deadline margin, the stalls.
    pub mcu: McuReport,
    /// The side receivers' readings of the walls the search found, and
    /// whether the fast runs were guarded.
    pub receivers: ReceiversReport,
    /// The run's turns, summarised (`--turns`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turns: Option<TurnSummary>,
    /// Where the axle was at the end of a competition that was not clean,
    /// m (for `mousetwin report`'s pictures of the failures).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failed_at: Option<[f64; 2]>,
}

fn run_line(r: &RunReport) -> RunLine {
    RunLine {
        kind: r.kind,
        time_s: r.time_s,
        cells: r.cells,
        turns: r.turns,
        score_s: r.score_s,
        bound_s: r.bound_s,
        margin_bound_s: r.margin_bound_s,
        split: r.split,
    }
}

/// The line of a run that could not be made.
pub fn failed(path: String, why: String) -> Line {
    Line {
        maze: path.clone(),
        path,
        solvable: None,
        clean: false,
        failure: Some(why),
        outcome: None,
        runs: Vec::new(),
        best_score_s: None,
        bound_s: None,
        contacts: 0,
        lost_steps: 0,
        touches: 0,
        mislocalised_s: None,
        peak_slip_m_s: 0.0,
        peak_lateral_mu_g: 0.0,
        maze_time_s: 0.0,
        mcu: McuReport::default(),
        receivers: ReceiversReport::default(),
        turns: None,
        failed_at: None,
    }
}

/// Runs the scene on the maze at `path`, measuring its turns if `turns`;
/// None when `stop` (Ctrl-C) ended the run early.
pub fn run_maze(
    base: &Loaded,
    path: &Path,
    stop: Option<&AtomicBool>,
    turns: bool,
) -> Option<Line> {
    match mazefile::read(path) {
        Ok(file) => {
            let mut loaded = base.clone();
            loaded.maze = file;
            run_loaded(&loaded, &path.display().to_string(), stop, turns)
        }
        Err(e) => Some(failed(path.display().to_string(), e.to_string())),
    }
}

/// Runs a loaded scene (its maze read from `path`), measuring its turns if
/// `turns`; None when `stop` ended the run early.
pub fn run_loaded(
    loaded: &Loaded,
    path: &str,
    stop: Option<&AtomicBool>,
    turns: bool,
) -> Option<Line> {
    let file = &loaded.maze;
    let mut line = Line {
        maze: file.name.clone(),
        solvable: Some(crate::grid::true_shortest(file).is_some()),
        ..failed(path.to_string(), String::new())
    };
    let options = Options {
        stop,
        turns,
        ..Options::default()
    };
    match twin::run_with(loaded, options) {
        Ok(_) if stop.is_some_and(|s| s.load(Ordering::Relaxed)) => return None,
        Ok(r) => {
            line.clean = r.clean();
            line.failure = match (&r.failure, r.contacts, r.lost_steps, r.touches) {
                (Some(f), ..) => Some(f.clone()),
                (None, 0, 0, 0) => None,
                (None, c, l, t) => Some(format!("{c} wall contacts, {l} lost steps, {t} touches")),
            };
            line.outcome = r.outcome;
            line.runs = r.runs.iter().map(run_line).collect();
            line.bound_s = r
                .runs
                .iter()
                .rfind(|r| r.kind == "fast")
                .and_then(|r| r.bound_s);
            line.best_score_s = r.best_score_s;
            line.contacts = r.contacts;
            line.lost_steps = r.lost_steps;
            line.touches = r.touches;
            line.mislocalised_s = r.mislocalised_s;
            line.peak_slip_m_s = r.peak_slip_m_s;
            line.peak_lateral_mu_g = r.peak_lateral_mu_g;
            line.maze_time_s = r.maze_time_s;
            line.mcu = r.mcu;
            line.receivers = r.receivers;
            line.turns = turns.then(|| TurnSummary::of(&r.turns));
            if !line.clean {
                line.failed_at = r.trajectory.last().map(|p| [p.x, p.y]);
            }
        }
        Err(e) => line.failure = Some(e.to_string()),
    }
    Some(line)
}

/// The kind of a failure, for counting: the judge's word for it.
pub fn failure_kind(failure: &str) -> &'static str {
    const KINDS: [(&str, &str); 10] = [
        ("crash", "crash"),
        // "stuck at …": the twin saw a stall (the firmware drove, the
        // mouse stood); "the search ended: stuck": the firmware stopped.
        ("stuck", "stall"),
        ("the search ended: lost", "lost"),
        ("the search ended: stuck", "stuck"),
        ("the search ended: sensor fault", "sensor fault"),
        ("time limit", "time limit"),
        ("interrupted", "interrupted"),
        ("the search", "search unfinished"),
        ("no fast run", "no fast run"),
        ("a fast run left", "off the plan"),
    ];
    KINDS
        .iter()
        .find(|(prefix, _)| failure.starts_with(prefix))
        .map_or(
            if failure.contains("wall contacts") {
                "contacts"
            } else {
                "other"
            },
            |&(_, kind)| kind,
        )
}

/// The `q` quantile of `v` (sorted in place; nearest rank).
fn quantile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

/// What a batch came to.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Summary {
    /// Maze files run.
    pub mazes: usize,
    /// Of them, solvable.
    pub solvable: usize,
    /// Solvable mazes completed cleanly.
    pub clean: usize,
    /// Failures of solvable mazes by kind (crash, lost, stuck, time limit,
    /// search unfinished, no fast run, off the plan, contacts, other).
    pub failures: BTreeMap<String, usize>,
    /// Files that could not be read or run.
    pub errors: usize,
    /// Mean search and fast-run times of the clean mazes, s.
    pub mean_search_s: Option<f64>,
    /// Mean fast-run time of the clean mazes, s.
    pub mean_fast_s: Option<f64>,
    /// The clean mazes' last fast run over its bound: median and 90th
    /// percentile.
    pub over_bound: Option<[f64; 2]>,
    /// The same over the bound at the robot's grip margin (the
    /// firmware's own envelope).
    pub over_envelope: Option<[f64; 2]>,
    /// The clean mazes' last fast runs by kind of cell, added up.
    pub split: Option<TimeSplit>,
    /// The clean mazes' median search speed (cells × pitch over the
    /// search run's time), m/s.
    pub median_search_m_s: Option<f64>,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Mazes in which a motor ran out of motion the main loop owed it.
    pub stalled: usize,
    /// Mazes whose fast runs the firmware guarded against dropouts.
    pub guarded: usize,
    /// The longest main-loop pass of the batch, ms.
    pub longest_pass_ms: f64,
    /// The smallest deadline margin of the batch, ms.
    pub smallest_margin_ms: Option<f64>,
    /// With `--turns`: the worst turns of the batch, each named by its
    /// maze (three a kind: least clearance, largest exit offset, largest
    /// lateral acceleration).
    pub worst_turns: Option<WorstTurns>,
}

/// The worst turns of a batch, with their mazes.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct WorstTurns {
    /// Turns measured in all.
    pub count: usize,
    /// The fast-run turns off their line or tight, in all.
    pub fast: FastTurns,
    /// Least clearance to a wall or post first.
    pub tightest: Vec<(String, TurnReport)>,
    /// Largest exit offset from the centre line first.
    pub widest_exit: Vec<(String, TurnReport)>,
    /// Largest peak lateral acceleration first.
    pub hardest: Vec<(String, TurnReport)>,
}

impl WorstTurns {
    /// The three worst of each kind over `lines`' turn summaries.
    fn of(lines: &[Line]) -> Option<WorstTurns> {
        let measured: Vec<_> = lines
            .iter()
            .filter_map(|l| l.turns.as_ref().map(|t| (l.maze.as_str(), t)))
            .collect();
        if measured.is_empty() {
            return None;
        }
        let worst = |pick: fn(&TurnSummary) -> &Option<TurnReport>, key: fn(&TurnReport) -> f64| {
            let mut all: Vec<(String, TurnReport)> = measured
                .iter()
                .filter_map(|(maze, s)| pick(s).clone().map(|t| (maze.to_string(), t)))
                .collect();
            all.sort_by(|a, b| key(&b.1).total_cmp(&key(&a.1)));
            all.truncate(3);
            all
        };
        Some(WorstTurns {
            count: measured.iter().map(|(_, s)| s.count).sum(),
            fast: measured
                .iter()
                .fold(FastTurns::default(), |all, (_, s)| all + s.fast),
            tightest: worst(|s| &s.tightest, |t| -t.clearance_mm),
            widest_exit: worst(|s| &s.widest_exit, |t| t.exit_offset_mm.abs()),
            hardest: worst(|s| &s.hardest, |t| t.peak_lateral_mu_g),
        })
    }
}

impl Summary {
    /// The summary of `lines`.
    pub fn of(lines: &[Line]) -> Summary {
        let mut s = Summary {
            mazes: lines.len(),
            ..Summary::default()
        };
        let mean = |v: Vec<f64>| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
        let (mut search, mut fast) = (Vec::new(), Vec::new());
        let (mut ratios, mut envelope, mut speeds) = (Vec::new(), Vec::new(), Vec::new());
        for l in lines {
            s.simulated_s += l.maze_time_s;
            s.stalled += (l.mcu.stalls > 0) as usize;
            s.guarded += l.receivers.guarded as usize;
            s.longest_pass_ms = s.longest_pass_ms.max(l.mcu.longest_pass_ms);
            if let Some(m) = l.mcu.smallest_margin_ms {
                s.smallest_margin_ms = Some(s.smallest_margin_ms.map_or(m, |x: f64| x.min(m)));
            }
            match l.solvable {
                None => s.errors += 1,
                Some(false) => {}
                Some(true) => {
                    s.solvable += 1;
                    if l.clean {
                        s.clean += 1;
                        search.extend(l.runs.iter().find(|r| r.kind == "search").map(|r| r.time_s));
                        let last_fast = l.runs.iter().rfind(|r| r.kind == "fast");
                        fast.extend(last_fast.map(|r| r.time_s));
                        ratios.extend(last_fast.and_then(|r| Some(r.time_s / r.bound_s?)));
                        envelope.extend(last_fast.and_then(|r| Some(r.time_s / r.margin_bound_s?)));
                        if let Some(split) = last_fast.and_then(|r| r.split) {
                            s.split = Some(s.split.unwrap_or_default().plus(&split));
                        }
                        speeds.extend(
                            l.runs
                                .iter()
                                .find(|r| r.kind == "search")
                                .map(|r| r.cells as f64 * crate::physics::world::CELL_M / r.time_s),
                        );
                    } else {
                        let kind = failure_kind(l.failure.as_deref().unwrap_or(""));
                        *s.failures.entry(kind.to_string()).or_default() += 1;
                    }
                }
            }
        }
        s.mean_search_s = mean(search);
        s.mean_fast_s = mean(fast);
        let median_p90 =
            |v: &mut Vec<f64>| (!v.is_empty()).then(|| [quantile(v, 0.5), quantile(v, 0.9)]);
        s.over_bound = median_p90(&mut ratios);
        s.over_envelope = median_p90(&mut envelope);
        s.median_search_m_s = (!speeds.is_empty()).then(|| quantile(&mut speeds, 0.5));
        s.worst_turns = WorstTurns::of(lines);
        s
    }

    /// The share of solvable mazes completed cleanly, %.
    pub fn clean_percent(&self) -> f64 {
        100.0 * self.clean as f64 / self.solvable.max(1) as f64
    }
}
