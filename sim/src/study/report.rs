//! Pictures of a batch (`mousetwin report`): the search and fast-run times
//! of the clean mazes and the fast runs over their bounds, the failures by
//! kind, and small drawings of the failed mazes with where each run ended,
//! from a batch's JSON lines.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::mazefile;
use crate::physics::world::{CELL_M, wall_boxes};
use crate::study::batch::failure_kind;

/// One maze of a batch, as its JSON line tells it.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchRun {
    /// The maze file.
    pub path: String,
    /// Whether the maze has a path from the start to the goal (None: the
    /// file could not be read).
    pub solvable: Option<bool>,
    /// Whether the competition went cleanly.
    pub clean: bool,
    /// Why not.
    pub failure: Option<String>,
    /// The search run's time, s.
    pub search_s: Option<f64>,
    /// The last fast run's time, s.
    pub fast_s: Option<f64>,
    /// The last fast run's time over its bound (the least time physics
    /// allows on its path).
    pub over_bound: Option<f64>,
    /// Where the axle was at the end of a run that was not clean, m.
    pub failed_at: Option<(f64, f64)>,
}

/// The runs of a batch's JSON lines file (`mousetwin batch --output`); a
/// line that is not a batch line is an error naming the file and line.
pub fn read(path: &Path) -> anyhow::Result<Vec<BatchRun>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    let mut runs = Vec::new();
    for (i, line) in text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
    {
        let at = || format!("{}:{}", path.display(), i + 1);
        let v: serde_json::Value = serde_json::from_str(line)
            .map_err(|e| anyhow!("{}: expected a batch line (JSON): {e}", at()))?;
        let (Some(file), Some(clean)) = (v["path"].as_str(), v["clean"].as_bool()) else {
            return Err(anyhow!(
                "{}: expected a batch line with `path` and `clean`",
                at()
            ));
        };
        let last = |kind: &str| {
            v["runs"]
                .as_array()
                .and_then(|runs| runs.iter().rfind(|r| r["kind"] == kind))
        };
        let time = |kind: &str| last(kind).and_then(|r| r["time_s"].as_f64());
        let over_bound =
            last("fast").and_then(|r| Some(r["time_s"].as_f64()? / r["bound_s"].as_f64()?));
        runs.push(BatchRun {
            path: file.to_string(),
            solvable: v["solvable"].as_bool(),
            clean,
            failure: v["failure"].as_str().map(str::to_string),
            search_s: time("search"),
            fast_s: time("fast"),
            over_bound,
            failed_at: v["failed_at"]
                .as_array()
                .and_then(|p| Some((p.first()?.as_f64()?, p.get(1)?.as_f64()?))),
        });
    }
    if runs.is_empty() {
        return Err(anyhow!(
            "{}: expected batch lines, found none",
            path.display()
        ));
    }
    Ok(runs)
}

/// Most failed mazes drawn.
const FAILED_DRAWN: usize = 8;
/// Picture width, and the height of a row of panels, pixels.
const WIDTH: u32 = 1500;
const ROW: u32 = 400;

/// Draws `runs` to the SVG file `out`: a row of the clean mazes' search
/// and fast-run times, their fast runs over their bounds (when the lines
/// carry bounds) and the failures by kind, then up to eight failed mazes,
/// each with a red ring where its run ended.
pub fn draw(out: &Path, runs: &[BatchRun]) -> anyhow::Result<()> {
    let failed: Vec<&BatchRun> = runs
        .iter()
        .filter(|r| r.solvable == Some(true) && !r.clean)
        .collect();
    let drawn = failed.len().min(FAILED_DRAWN);
    let rows = 1 + drawn.div_ceil(4) as u32;
    let root = SVGBackend::new(out, (WIDTH, rows * ROW)).into_drawing_area();
    let fail = |e: &dyn std::fmt::Display| anyhow!("{}: drawing: {e}", out.display());
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let (top, bottom) = root.split_vertically(ROW);
    let clean = |f: fn(&BatchRun) -> Option<f64>| -> Vec<f64> {
        runs.iter().filter(|r| r.clean).filter_map(f).collect()
    };
    let ratios = clean(|r| r.over_bound);
    let panels = top.split_evenly((1, if ratios.is_empty() { 3 } else { 4 }));
    let solvable = runs.iter().filter(|r| r.solvable == Some(true)).count();
    let title = format!(
        "search run, {} clean of {solvable} solvable (s)",
        clean(|r| r.search_s).len()
    );
    histogram(
        &panels[0],
        &title,
        &clean(|r| r.search_s),
        RGBColor(20, 60, 200),
    )
    .map_err(|e| fail(&e))?;
    histogram(
        &panels[1],
        "fast run, clean mazes (s)",
        &clean(|r| r.fast_s),
        RGBColor(230, 120, 0),
    )
    .map_err(|e| fail(&e))?;
    if !ratios.is_empty() {
        histogram(
            &panels[2],
            "fast run over its bound, clean mazes (×)",
            &ratios,
            RGBColor(120, 40, 160),
        )
        .map_err(|e| fail(&e))?;
    }
    let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
    for r in &failed {
        *kinds
            .entry(failure_kind(r.failure.as_deref().unwrap_or("")))
            .or_default() += 1;
    }
    failures(panels.last().expect("three or four panels"), &kinds).map_err(|e| fail(&e))?;
    if drawn > 0 {
        let cells = bottom.split_evenly((rows as usize - 1, 4));
        for (area, run) in cells.iter().zip(&failed) {
            failed_maze(area, run).map_err(|e| fail(&e))?;
        }
    }
    root.present()
        .with_context(|| format!("{}: cannot write", out.display()))?;
    Ok(())
}

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type Drawn = Result<(), DrawingAreaErrorKind<std::io::Error>>;

/// A histogram of `values` in 20 bins.
fn histogram(area: &Area, title: &str, values: &[f64], colour: RGBColor) -> Drawn {
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (lo, hi) = if values.is_empty() {
        (0.0, 1.0)
    } else {
        (lo.floor(), hi.ceil().max(lo.floor() + 1.0))
    };
    let width = (hi - lo) / 20.0;
    let mut counts = [0usize; 20];
    for &v in values {
        counts[(((v - lo) / width) as usize).min(19)] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(0).max(1);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(lo..hi, 0..top + 1)?;
    chart
        .configure_mesh()
        .x_labels(6)
        .x_label_formatter(&|x| format!("{x}"))
        .y_desc("mazes")
        .draw()?;
    chart.draw_series(counts.iter().enumerate().map(|(i, &n)| {
        let x0 = lo + i as f64 * width;
        Rectangle::new([(x0, 0), (x0 + width, n)], colour.filled())
    }))?;
    Ok(())
}

/// A bar per failure kind, with its count.
fn failures(area: &Area, kinds: &BTreeMap<&str, usize>) -> Drawn {
    let total: usize = kinds.values().sum();
    let top = kinds.values().copied().max().unwrap_or(0).max(1);
    let mut chart = ChartBuilder::on(area)
        .caption(format!("failures by kind ({total})"), ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(0..kinds.len().max(1), 0..top + 1)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_label_formatter(&|_| String::new())
        .y_desc("mazes")
        .draw()?;
    chart.draw_series(kinds.iter().enumerate().map(|(i, (_, &n))| {
        Rectangle::new(
            [(i, 0), (i + 1, n)],
            RGBColor(200, 40, 40).mix(0.8).filled(),
        )
    }))?;
    chart.draw_series(kinds.iter().enumerate().map(|(i, (kind, n))| {
        Text::new(
            format!("{kind} {n}"),
            (i, *n),
            ("sans-serif", 14).into_font(),
        )
    }))?;
    Ok(())
}

/// The failed run's maze, a red ring where it ended, and its failure.
fn failed_maze(area: &Area, run: &BatchRun) -> Drawn {
    let name = Path::new(&run.path)
        .file_name()
        .map_or(run.path.clone(), |n| n.to_string_lossy().into_owned());
    let kind = failure_kind(run.failure.as_deref().unwrap_or(""));
    let caption = format!("{name}: {kind}");
    let Ok(file) = mazefile::read(Path::new(&run.path)) else {
        area.draw_text(
            &format!("{caption} (maze file not found)"),
            &("sans-serif", 14).into_text_style(area),
            (10, 10),
        )?;
        return Ok(());
    };
    let (w, h) = (
        file.maze.width() as f64 * CELL_M,
        file.maze.height() as f64 * CELL_M,
    );
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 14))
        .margin(8)
        .build_cartesian_2d(-0.02..w + 0.02, -0.02..h + 0.02)?;
    chart.draw_series(wall_boxes(&file).into_iter().map(|(x, y, hx, hy)| {
        Rectangle::new(
            [(x - hx, y + hy), (x + hx, y - hy)],
            RGBColor(120, 120, 120).filled(),
        )
    }))?;
    if let Some((x, y)) = run.failed_at {
        chart.draw_series([Circle::new((x, y), 9, RED.stroke_width(3))])?;
    }
    Ok(())
}
