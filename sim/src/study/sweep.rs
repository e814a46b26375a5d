//! Parameter sweeps: a scene run over the cross product of parameter
//! values (`robot.tyre_mu=0.5,0.6,0.7`), each combination over one or
//! more mazes, with a plot of a result against one parameter.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use plotters::prelude::*;
use serde::Serialize;

use crate::robot::Robot;
use crate::scene::{Loaded, Scene};
use crate::study::batch::{self, Line};

/// One `--set NAME=V1,V2,…`: a parameter and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// `robot.…` or `scene.…`, a field path as the RON files spell it
    /// (`robot.motor.step_angle_deg`).
    pub name: String,
    /// The values, as written.
    pub values: Vec<String>,
}

impl std::str::FromStr for Param {
    type Err = String;

    fn from_str(s: &str) -> Result<Param, String> {
        let (name, values) = s
            .split_once('=')
            .ok_or_else(|| format!("`{s}`: expected NAME=V1,V2,… (e.g. robot.tyre_mu=0.5,0.7)"))?;
        let name = name.trim().to_string();
        if !(name.starts_with("robot.") || name.starts_with("scene.")) {
            return Err(format!(
                "`{name}`: a parameter starts with robot. or scene."
            ));
        }
        let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
        if values.iter().any(String::is_empty) {
            return Err(format!("`{s}`: an empty value"));
        }
        Ok(Param { name, values })
    }
}

/// Every combination of the parameters' values, the first parameter
/// varying slowest.
pub fn combinations(params: &[Param]) -> Vec<Vec<(String, String)>> {
    let mut out = vec![Vec::new()];
    for p in params {
        out = out
            .into_iter()
            .flat_map(|combo| {
                p.values.iter().map(move |v| {
                    let mut c = combo.clone();
                    c.push((p.name.clone(), v.clone()));
                    c
                })
            })
            .collect();
    }
    out
}

fn value(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|_| serde_json::Value::String(text.to_string()))
}

fn set(doc: &mut serde_json::Value, path: &str, text: &str, full: &str) -> Result<(), String> {
    let mut at = doc;
    for key in path.split('.') {
        let fields: Vec<String> = at
            .as_object()
            .map(|o| o.keys().cloned().collect())
            .unwrap_or_default();
        at = at.get_mut(key).ok_or_else(|| {
            format!(
                "`{full}`: no field `{key}` there (expected one of: {})",
                fields.join(", ")
            )
        })?;
    }
    *at = value(text);
    Ok(())
}

/// `base` with one combination applied, checked as the RON readers check
/// a file (an impossible value is an error naming the field).
pub fn apply(base: &Loaded, combo: &[(String, String)]) -> Result<Loaded, String> {
    let mut robot = serde_json::to_value(&base.robot).map_err(|e| e.to_string())?;
    let mut scene = serde_json::to_value(&base.scene).map_err(|e| e.to_string())?;
    for (name, v) in combo {
        let (doc, path) = match name.split_once('.') {
            Some(("robot", rest)) => (&mut robot, rest),
            Some(("scene", rest)) => (&mut scene, rest),
            _ => {
                return Err(format!(
                    "`{name}`: a parameter starts with robot. or scene."
                ));
            }
        };
        set(doc, path, v, name)?;
    }
    let label = |what: &str| {
        let values: Vec<_> = combo.iter().map(|(n, v)| format!("{n}={v}")).collect();
        PathBuf::from(format!("{what} with {}", values.join(" ")))
    };
    let as_ron = |doc: &serde_json::Value, what: &str| -> Result<String, String> {
        let text = match what {
            "robot" => ron::to_string(
                &serde_json::from_value::<Robot>(doc.clone())
                    .map_err(|e| format!("{}: {e}", label(what).display()))?,
            ),
            _ => ron::to_string(
                &serde_json::from_value::<Scene>(doc.clone())
                    .map_err(|e| format!("{}: {e}", label(what).display()))?,
            ),
        };
        text.map_err(|e| e.to_string())
    };
    let robot =
        Robot::parse(&label("robot"), &as_ron(&robot, "robot")?).map_err(|e| e.to_string())?;
    let scene_text = as_ron(&scene, "scene")?;
    let (scene, strategy) =
        Scene::parse(&label("scene"), &scene_text).map_err(|e| e.to_string())?;
    scene
        .faults
        .check(&label("scene"), &scene_text, &robot)
        .map_err(|e| e.to_string())?;
    crate::scene::check_profile(&scene, &robot)
        .map_err(|e| format!("{}: profile: {e}", label("scene").display()))?;
    let mut loaded = base.clone();
    loaded.robot = robot;
    loaded.scene = scene;
    loaded.strategy = strategy;
    Ok(loaded)
}

/// One run of a sweep: the batch line with the combination that made it.
#[derive(Clone, Debug, Serialize)]
pub struct SweepLine {
    /// The parameter values, as written.
    pub params: std::collections::BTreeMap<String, String>,
    /// The run.
    #[serde(flatten)]
    pub line: Line,
}

/// Runs one combination on the maze at `maze` (or the scene's own maze);
/// None when `stop` (Ctrl-C) ended the run early.
pub fn run_combination(
    base: &Loaded,
    combo: &[(String, String)],
    maze: Option<&Path>,
    stop: Option<&AtomicBool>,
) -> Option<SweepLine> {
    let params = combo.iter().cloned().collect();
    let line = match apply(base, combo) {
        Ok(loaded) => match maze {
            Some(path) => batch::run_maze(&loaded, path, stop, false)?,
            None => batch::run_loaded(&loaded, &loaded.path.display().to_string(), stop, false)?,
        },
        Err(e) => batch::failed(
            maze.map_or("(scene maze)".into(), |p| p.display().to_string()),
            e,
        ),
    };
    Some(SweepLine { params, line })
}

/// One combination's summary.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// The parameter values.
    pub params: Vec<(String, String)>,
    /// The batch summary of its runs.
    pub summary: batch::Summary,
}

/// The summary of each combination, in the order of `combos`.
pub fn rows(combos: &[Vec<(String, String)>], lines: &[SweepLine]) -> Vec<Row> {
    combos
        .iter()
        .map(|combo| {
            let mine: Vec<Line> = lines
                .iter()
                .filter(|l| combo.iter().all(|(n, v)| l.params.get(n) == Some(v)))
                .map(|l| l.line.clone())
                .collect();
            Row {
                params: combo.clone(),
                summary: batch::Summary::of(&mine),
            }
        })
        .collect()
}

/// Plots, against parameter `x` (numeric values), the mean fast-run time
/// of the clean runs and the share of solvable runs that failed, to an SVG
/// file; rows with the same `x` (other parameters varying) are pooled.
pub fn plot(path: &Path, x: &str, rows: &[Row]) -> anyhow::Result<()> {
    let mut points: Vec<(f64, batch::Summary)> = Vec::new();
    for r in rows {
        let Some((_, v)) = r.params.iter().find(|(n, _)| n == x) else {
            anyhow::bail!("--plot-x {x}: not a swept parameter");
        };
        let v: f64 = v
            .parse()
            .map_err(|_| anyhow::anyhow!("--plot-x {x}: value `{v}` is not a number"))?;
        match points.iter_mut().find(|(px, _)| *px == v) {
            Some((_, s)) => {
                let (a, b) = (s.clean as f64, r.summary.clean as f64);
                s.mean_fast_s = match (s.mean_fast_s, r.summary.mean_fast_s) {
                    (Some(m), Some(n)) => Some((m * a + n * b) / (a + b)),
                    (m, n) => m.or(n),
                };
                s.clean += r.summary.clean;
                s.solvable += r.summary.solvable;
            }
            None => points.push((v, r.summary.clone())),
        }
    }
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let fail = |e: &dyn std::fmt::Display| anyhow::anyhow!("{}: drawing: {e}", path.display());
    let root = SVGBackend::new(path, (720, 640)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let (top, bottom) = root.split_vertically(320);
    let (x0, x1) = (
        points.first().map_or(0.0, |p| p.0),
        points.last().map_or(1.0, |p| p.0),
    );
    let pad = ((x1 - x0) * 0.05).max(1e-9);
    let times: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|(x, s)| s.mean_fast_s.map(|t| (*x, t)))
        .collect();
    let t_max = times.iter().map(|p| p.1).fold(0.0, f64::max) * 1.15 + 1e-9;
    let rates: Vec<(f64, f64)> = points
        .iter()
        .map(|(x, s)| (*x, 100.0 - s.clean_percent()))
        .collect();
    let xs = x0 - pad..x1 + pad;
    let caption = format!("mean fast-run time (clean runs) against {x}");
    panel(
        &top,
        &caption,
        x,
        "s",
        (xs.clone(), 0.0..t_max),
        &times,
        BLUE,
    )
    .map_err(|e| fail(&e))?;
    let caption = format!("failed runs (% of solvable) against {x}");
    panel(&bottom, &caption, x, "%", (xs, 0.0..100.0), &rates, RED).map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}

/// One panel of the sweep plot: `points` as a line with dots.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    caption: &str,
    x: &str,
    y: &str,
    (xs, ys): (std::ops::Range<f64>, std::ops::Range<f64>),
    points: &[(f64, f64)],
    colour: RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(xs, ys)?;
    chart.configure_mesh().x_desc(x).y_desc(y).draw()?;
    chart.draw_series(LineSeries::new(
        points.iter().copied(),
        colour.stroke_width(2),
    ))?;
    chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
    Ok(())
}
