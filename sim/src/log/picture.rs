//! A picture of a run (SVG, with plotters): the maze's walls, the walls
//! the firmware came to know, and the path the mouse drove, each timed run
//! in its own colour. The viewers need a GPU; this needs nothing.

use std::path::Path;

use anyhow::{Context, anyhow};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::log::record::known_wall_segments;
use crate::mazefile::MazeFile;
use crate::physics::world::{CELL_M, wall_boxes};
use crate::twin::TwinReport;

/// Pixels per metre.
const SCALE: f64 = 250.0;

/// A chart over the maze, in metres.
pub type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws a picture of `file` to the SVG file `path`: `caption` above, and
/// on the maze what `under` draws, its walls (grey), then what `over`
/// draws.
pub fn maze_picture(
    path: &Path,
    file: &MazeFile,
    caption: &str,
    under: impl FnOnce(&mut Chart) -> anyhow::Result<()>,
    over: impl FnOnce(&mut Chart) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let (w, h) = (
        file.maze.width() as f64 * CELL_M,
        file.maze.height() as f64 * CELL_M,
    );
    let margin = 0.02;
    let size = (
        ((w + 2.0 * margin) * SCALE) as u32,
        ((h + 2.0 * margin) * SCALE) as u32 + 30,
    );
    let root = SVGBackend::new(path, size).into_drawing_area();
    let fail = |e: &dyn std::fmt::Display| anyhow!("{}: drawing: {e}", path.display());
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let (title, area) = root.split_vertically(30);
    title
        .draw_text(
            caption,
            &("sans-serif", 15).into_text_style(&title),
            (10, 6),
        )
        .map_err(|e| fail(&e))?;
    let mut chart = ChartBuilder::on(&area)
        .build_cartesian_2d(-margin..w + margin, -margin..h + margin)
        .map_err(|e| fail(&e))?;
    under(&mut chart)?;
    chart
        .draw_series(wall_boxes(file).into_iter().map(|(x, y, hx, hy)| {
            Rectangle::new(
                [(x - hx, y + hy), (x + hx, y - hy)],
                RGBColor(200, 200, 200).filled(),
            )
        }))
        .map_err(|e| fail(&e))?;
    over(&mut chart)?;
    root.present()
        .with_context(|| format!("{}: cannot write", path.display()))?;
    Ok(())
}

/// A plotters error as this crate's.
pub fn drawing_error(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("drawing: {e}")
}

/// Draws `report`'s run in `file` to the SVG file `path`.
pub fn draw(path: &Path, file: &MazeFile, report: &TwinReport) -> anyhow::Result<()> {
    let caption = format!(
        "{}: {} (red: walls the firmware knew; blue: search, orange: fast run)",
        report.maze,
        report
            .runs
            .iter()
            .map(|r| format!("{} {:.2} s", r.kind, r.time_s))
            .collect::<Vec<_>>()
            .join(", ")
    );
    maze_picture(
        path,
        file,
        &caption,
        |_| Ok(()),
        |chart| {
            chart
                .draw_series(
                    known_wall_segments(&report.known_walls, CELL_M)
                        .into_iter()
                        .map(|[a, b]| PathElement::new(vec![a, b], RED.stroke_width(2))),
                )
                .map_err(drawing_error)?;
            chart
                .draw_series(
                    stretches(report)
                        .into_iter()
                        .map(|(c, points)| PathElement::new(points, c.stroke_width(2))),
                )
                .map_err(drawing_error)?;
            Ok(())
        },
    )
    .with_context(|| path.display().to_string())
}

/// The path driven as stretches of one colour each: blue in the search
/// run, orange in a fast run, grey between runs.
fn stretches(report: &TwinReport) -> Vec<(RGBColor, Vec<(f64, f64)>)> {
    // Colour each 10 ms sample by the timed run it belongs to.
    let colour = |t: f64| {
        report
            .runs
            .iter()
            .find(|r| t >= r.start_s && t <= r.start_s + r.time_s)
            .map_or(RGBColor(150, 150, 150), |r| match r.kind {
                "fast" => RGBColor(230, 120, 0),
                _ => RGBColor(20, 60, 200),
            })
    };
    // One line per stretch of one colour (the path's samples are 10 ms
    // apart, the first at 10 ms).
    let mut stretches: Vec<(RGBColor, Vec<(f64, f64)>)> = Vec::new();
    for (i, p) in report.trajectory.iter().enumerate() {
        let c = colour((i + 1) as f64 * 0.01);
        match stretches.last_mut() {
            Some((last, points)) if *last == c => points.push((p.x, p.y)),
            _ => {
                let mut points: Vec<_> = stretches
                    .last()
                    .and_then(|(_, ps)| ps.last().copied())
                    .into_iter()
                    .collect();
                points.push((p.x, p.y));
                stretches.push((c, points));
            }
        }
    }
    stretches
}
