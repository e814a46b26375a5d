//! A picture of an mms mouse's run (SVG): the maze, the cells as the
//! mouse coloured and labelled them, the walls it set, and the path it
//! drove; in physics mode also the walls the firmware read.

use std::path::Path;

use anyhow::Context;
use plotters::prelude::*;

use super::MmsReport;
use super::annotations::{mouse_wall_segments, rgb};
use crate::log::picture::{Chart, drawing_error, maze_picture};
use crate::log::record::known_wall_segments;
use crate::mazefile::MazeFile;
use crate::physics::world::CELL_M;

/// Draws `report`'s run on `file` to the SVG file `path`.
pub fn draw(path: &Path, file: &MazeFile, report: &MmsReport) -> anyhow::Result<()> {
    let known = if report.known_walls.is_some() {
        "red: read by the firmware, "
    } else {
        ""
    };
    let caption = format!(
        "{} ({}, {}): walls {known}purple: set by the mouse; blue: its path",
        report.maze,
        report.mode,
        if report.solved {
            "solved"
        } else {
            "not solved"
        },
    );
    let a = &report.annotations;
    let under = |chart: &mut Chart| {
        chart
            .draw_series(a.colors.iter().map(|(&(x, y), &c)| {
                let [r, g, b] = rgb(c);
                let (x0, y0) = (x as f64 * CELL_M, y as f64 * CELL_M);
                Rectangle::new(
                    [(x0, y0 + CELL_M), (x0 + CELL_M, y0)],
                    RGBColor(r, g, b).mix(0.35).filled(),
                )
            }))
            .map_err(drawing_error)?;
        Ok(())
    };
    let over =
        |chart: &mut Chart| {
            if let Some(known) = &report.known_walls {
                chart
                    .draw_series(
                        known_wall_segments(known, CELL_M)
                            .into_iter()
                            .map(|[a, b]| PathElement::new(vec![a, b], RED.stroke_width(5))),
                    )
                    .map_err(drawing_error)?;
            }
            chart
                .draw_series(mouse_wall_segments(a).into_iter().map(|[p, q]| {
                    PathElement::new(vec![p, q], RGBColor(140, 40, 170).stroke_width(3))
                }))
                .map_err(drawing_error)?;
            let style = ("sans-serif", 11).into_font().color(&BLACK);
            chart
                .draw_series(a.texts.iter().map(|(&(x, y), t)| {
                    let at = ((x as f64 + 0.3) * CELL_M, (y as f64 + 0.6) * CELL_M);
                    Text::new(t.clone(), at, style.clone())
                }))
                .map_err(drawing_error)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    report.trail.clone(),
                    RGBColor(20, 60, 200).stroke_width(2),
                )))
                .map_err(drawing_error)?;
            Ok(())
        };
    maze_picture(path, file, &caption, under, over).with_context(|| path.display().to_string())
}
