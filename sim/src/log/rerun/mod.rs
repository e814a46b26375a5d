//! A run shown in the Rerun viewer (rerun 0.36 SDK, no analytics): saved
//! to an `.rrd` file, streamed to a spawned viewer, or to one already
//! running, on a `sim_time` timeline.
//!
//! Entities: `maze/walls` (static), `maze/known_walls` (the firmware's map
//! as it grows), `maze/step_map` (an image, one pixel a cell, scaled to the
//! maze) and `maze/step_values`, `maze/mouse` (outline and heading) and
//! `maze/mouse/body` (a disc), `maze/believed` (the firmware's cell, at its
//! decisions), `maze/trajectory/{between,search,fast}/NNNN` (the path, an
//! entity per kind of run and 10 s, so that the whole path so far is
//! always drawn, a fast run on top),
//! `maze/ir` (the rays coloured by level, hit points), `plots/…` (wheel
//! speeds, step rates, slip, acceleration against μ·g, receiver codes),
//! `events` and `about`. The blueprint opens three tabs: the maze, the
//! drive, the sensors.

mod frames;

use std::path::PathBuf;

use anyhow::{Context, anyhow};
use firmware_core::{Cell, Maze, StepMap, UNREACHABLE};
use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial2DView, Tabs, TextDocumentView,
    TextLogView, TimeSeriesView, Vertical,
};
use rerun::{RecordingStream, RecordingStreamBuilder};

use crate::log::record::{Event, Frame, Level, Recorder, RunInfo, known_wall_segments};
use crate::mms::annotations::{Annotations, mouse_wall_segments, rgb};
use crate::physics::world::{CELL_M, WALL_M};

/// Where a Rerun recording goes.
#[derive(Clone, Debug, PartialEq)]
pub enum Sink {
    /// An `.rrd` file.
    File(PathBuf),
    /// A viewer this command starts (the `rerun` executable on the PATH).
    Spawn,
    /// A viewer already running at this gRPC proxy URL, e.g.
    /// `rerun+http://127.0.0.1:9876/proxy`.
    Connect(String),
}

/// A Rerun recording being made.
pub struct RerunLog {
    rec: RecordingStream,
    outline: Vec<(f64, f64)>,
    sensors: Vec<String>,
    /// The frames of the current [`CHUNK_S`], sent as columns when it ends:
    /// one chunk per entity per 10 s instead of one per frame.
    frames: Vec<Frame>,
    chunk: u64,
    /// Where the last chunk's path ended.
    path_end: Option<(f32, f32)>,
    /// When the timed run under way changed, and to what ("search",
    /// "fast", None between runs), from the events.
    runs: Vec<(f64, Option<&'static str>)>,
    /// The believed cell's centre last sent.
    believed: Option<(f32, f32)>,
    error: Option<anyhow::Error>,
}

/// Simulated seconds of frames sent together (one chunk per entity).
const CHUNK_S: f64 = 10.0;

/// Frames between two rows of the growing path (half a second).
const PATH_EVERY: usize = 50;

/// Half the width of the path drawn, m: 24 mm wide, about 3 pixels when
/// the whole maze fills a 400-pixel view (the viewer check fails on a
/// hairline).
const TRAJECTORY_RADIUS_M: f32 = 0.012;

fn c32((r, g, b): (f64, f64, f64)) -> rerun::Color {
    rerun::Color::from_rgb((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8)
}

/// The path's kinds of run, in drawing order, and their colours: grey
/// between runs, blue in the search run, orange in a fast run.
const RUN_NAMES: [&str; 3] = ["between", "search", "fast"];
const RUN_COLOURS: [(u8, u8, u8); 3] = [(130, 130, 130), (20, 60, 200), (230, 120, 0)];

/// The index in [`RUN_NAMES`] of a run.
fn run_kind(run: Option<&str>) -> usize {
    match run {
        None => 0,
        Some("search") => 1,
        Some(_) => 2,
    }
}

/// One kind of run's rows of a chunk's path: the strips of each row (the
/// stretches so far), when.
#[derive(Default)]
struct Rows {
    times: Vec<f64>,
    strips: Vec<Vec<(f32, f32)>>,
    per_row: Vec<usize>,
}

fn pt((x, y): (f64, f64)) -> (f32, f32) {
    (x as f32, y as f32)
}

/// The viewer's layout: three tabs. "Maze": the maze beside the events
/// and a note on what is drawn; "Drive": the time series of the wheels
/// and the accelerations; "Sensors": the receivers' codes.
fn blueprint() -> Blueprint {
    let maze = Spatial2DView::new("Maze").with_origin("maze");
    let side = Vertical::new([
        TextLogView::new("Events").with_origin("events").into(),
        TextDocumentView::new("What is drawn")
            .with_origin("about")
            .into(),
    ])
    .with_row_shares([0.65, 0.35]);
    let maze_tab = Horizontal::new([maze.into(), side.into()])
        .with_name("Maze")
        .with_column_shares([0.7, 0.3]);
    let drive = Vertical::new([
        TimeSeriesView::new("Acceleration / μ·g (10 ms means)")
            .with_origin("plots/accel_mu_g")
            .into(),
        // Raw, a physics step at each frame: there, but not shown until
        // made visible in the blueprint panel.
        TimeSeriesView::new("Acceleration / μ·g (raw)")
            .with_origin("plots/accel_raw_mu_g")
            .with_visible(false)
            .into(),
        TimeSeriesView::new("Step rates (steps/s)")
            .with_origin("plots/step_rate")
            .into(),
        TimeSeriesView::new("Wheel speeds (rad/s)")
            .with_origin("plots/wheel_speed")
            .into(),
        TimeSeriesView::new("Slip (m/s)")
            .with_origin("plots/slip")
            .into(),
    ])
    .with_name("Drive");
    let sensors = Vertical::new([TimeSeriesView::new("Receiver codes (table 4.2)")
        .with_origin("plots/ir_code")
        .into()])
    .with_name("Sensors");
    // The side panels start folded: the views get the whole window.
    Blueprint::new(Tabs::new([maze_tab.into(), drive.into(), sensors.into()]))
        .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
}

/// What the maze view draws, for its side panel.
const ABOUT: &str = "\
**Maze**: walls and posts (grey), the walls the firmware knows (red), its \
step map (cells shaded from blue, near the goal, to orange; zoom in for the \
values).

**Path**: blue in the search run, orange in a fast run, grey between runs.

**Mouse**: the dark disc and the light outline are the true pose, the \
line from the disc its heading. \
The **green square** is the cell the firmware believes it is in: it moves \
when the firmware decides, eight steps before the mouse reaches that \
cell's edge, so it leads or lags the body by up to a cell. The firmware \
keeps no finer estimate.

**IR rays**: one per receiver, coloured by the code it reports (table 4.2); \
the codes over time are in the Sensors tab.";

impl RerunLog {
    /// A recording to every sink given (at least one).
    pub fn new(sinks: &[Sink]) -> anyhow::Result<RerunLog> {
        if sinks.is_empty() {
            return Err(anyhow!(
                "a Rerun recording needs a file, --spawn or --connect"
            ));
        }
        let mut boxed: Vec<Box<dyn rerun::sink::LogSink>> = Vec::new();
        for sink in sinks {
            let url = match sink {
                Sink::File(path) => {
                    let file = rerun::sink::FileSink::new(path)
                        .with_context(|| format!("{}: cannot create", path.display()))?;
                    boxed.push(Box::new(file));
                    continue;
                }
                Sink::Spawn => {
                    let opts = rerun::SpawnOptions::default();
                    rerun::spawn(&opts).context("starting the Rerun viewer (is `rerun` on the PATH? pip install rerun-sdk==0.36.3)")?;
                    format!("rerun+http://{}/proxy", opts.connect_addr())
                }
                Sink::Connect(url) => url.clone(),
            };
            let uri = url.parse().with_context(|| {
                format!("{url}: not a Rerun proxy URL (rerun+http://HOST:PORT/proxy)")
            })?;
            boxed.push(Box::new(rerun::sink::GrpcSink::new(uri)));
        }
        let rec = RecordingStreamBuilder::new("mousetwin")
            .with_blueprint(blueprint())
            .set_sinks(boxed)
            .context("starting the Rerun recording")?;
        // Only simulated time: the recording then does not depend on the host.
        rec.set_log_time_enabled(false);
        rec.set_log_tick_enabled(false);
        Ok(RerunLog {
            rec,
            outline: Vec::new(),
            sensors: Vec::new(),
            frames: Vec::new(),
            chunk: 0,
            path_end: None,
            runs: Vec::new(),
            believed: None,
            error: None,
        })
    }

    /// The static styles of the entities sent as columns, and the static
    /// entities beside the maze (the step map's scale, the note).
    fn log_styles(&mut self) {
        let styles: [(&str, rerun::LineStrips2D); 2] = [
            (
                "maze/mouse",
                rerun::LineStrips2D::update_fields()
                    .with_colors([rerun::Color::from_rgb(120, 190, 255)])
                    .with_radii([0.003])
                    .with_draw_order(5.0),
            ),
            (
                "maze/ir",
                rerun::LineStrips2D::update_fields()
                    .with_radii([0.004])
                    .with_draw_order(6.0),
            ),
        ];
        for (entity, style) in styles {
            let r = self.rec.log_static(entity, &style);
            self.keep(r);
        }
        let r = self.rec.log_static(
            "maze/mouse/body",
            &rerun::Points2D::update_fields()
                .with_radii([0.035])
                .with_colors([rerun::Color::from_rgb(10, 40, 140)])
                .with_draw_order(4.5),
        );
        self.keep(r);
        let r = self.rec.log_static(
            "maze/believed",
            &rerun::Boxes2D::update_fields()
                .with_radii([0.004])
                .with_colors([rerun::Color::from_rgb(0, 170, 60)])
                .with_draw_order(4.0),
        );
        self.keep(r);
        let r = self.rec.log_static(
            "maze/ir/hits",
            &rerun::Points2D::update_fields()
                .with_radii([0.009])
                .with_draw_order(6.0),
        );
        self.keep(r);
        let r = self.rec.log_static(
            "maze/step_map",
            &rerun::Transform3D::from_scale(CELL_M as f32),
        );
        self.keep(r);
        let r = self
            .rec
            .log_static("about", &rerun::TextDocument::from_markdown(ABOUT));
        self.keep(r);
        let r = self.rec.log_static(
            "plots/ir_code",
            &rerun::SeriesLines::new().with_names(self.sensors.clone()),
        );
        self.keep(r);
        for (entity, names) in [
            ("plots/wheel_speed", ["left", "right"]),
            ("plots/step_rate", ["left", "right"]),
            ("plots/slip", ["left", "right"]),
        ] {
            let r = self
                .rec
                .log_static(entity, &rerun::SeriesLines::new().with_names(names));
            self.keep(r);
        }
        for entity in ["plots/accel_mu_g", "plots/accel_raw_mu_g"] {
            let r = self.rec.log_static(
                entity,
                &rerun::SeriesLines::new().with_names(["lateral", "forward"]),
            );
            self.keep(r);
        }
    }

    fn keep(&mut self, r: rerun::RecordingStreamResult<()>) {
        if let Err(e) = r
            && self.error.is_none()
        {
            self.error = Some(anyhow!("Rerun: {e}"));
        }
    }

    fn time(&self, t_s: f64) {
        self.rec.set_duration_secs("sim_time", t_s);
    }

    fn send(
        &mut self,
        entity: impl Into<rerun::EntityPath>,
        times: &[f64],
        columns: rerun::SerializationResult<Vec<rerun::SerializedComponentColumn>>,
    ) {
        let r = columns.map_err(Into::into).and_then(|columns| {
            let time = rerun::TimeColumn::new_duration_secs("sim_time", times.iter().copied());
            self.rec.send_columns(entity, [time], columns)
        });
        self.keep(r);
    }
}

impl Recorder for RerunLog {
    fn begin(&mut self, info: &RunInfo) {
        self.outline = info.outline.clone();
        self.sensors = info.sensors.clone();
        let boxes = rerun::Boxes2D::from_centers_and_half_sizes(
            info.walls.iter().map(|&(x, y, _, _)| pt((x, y))),
            info.walls.iter().map(|&(_, _, hx, hy)| pt((hx, hy))),
        )
        .with_colors([rerun::Color::from_rgb(190, 190, 190)]);
        let r = self
            .rec
            .log_static("maze/walls", &boxes.with_draw_order(1.0));
        self.keep(r);
        self.log_styles();
        let text = format!(
            "scene {}, robot {}, maze {}, seed {}, mousetwin {}",
            info.scene,
            info.robot,
            info.maze,
            info.seed,
            env!("CARGO_PKG_VERSION")
        );
        self.time(0.0);
        let r = self.rec.log("events", &rerun::TextLog::new(text));
        self.keep(r);
    }

    fn frame(&mut self, f: &Frame) {
        let chunk = (f.t_s / CHUNK_S).floor() as u64;
        if chunk != self.chunk {
            self.flush_frames();
            self.chunk = chunk;
        }
        self.frames.push(f.clone());
    }

    fn walls(&mut self, t_s: f64, maze: &Maze) {
        self.time(t_s);
        let strips = known_wall_segments(maze, CELL_M)
            .into_iter()
            .map(|s| s.map(pt).to_vec());
        let r = self.rec.log(
            "maze/known_walls",
            &rerun::LineStrips2D::new(strips)
                .with_colors([rerun::Color::from_rgb(220, 30, 30)])
                .with_radii([(WALL_M / 3.0) as f32])
                .with_draw_order(2.0),
        );
        self.keep(r);
    }

    fn annotations(&mut self, t_s: f64, notes: &Annotations) {
        self.time(t_s);
        let cell = |x: i32, y: i32| pt(((x as f64 + 0.5) * CELL_M, (y as f64 + 0.5) * CELL_M));
        // Rerun draws boxes as outlines: a coloured cell is a thick frame.
        let half = pt((0.4 * CELL_M, 0.4 * CELL_M));
        let colors = rerun::Boxes2D::from_centers_and_half_sizes(
            notes.colors.keys().map(|&(x, y)| cell(x, y)),
            notes.colors.keys().map(|_| half),
        )
        .with_colors(notes.colors.values().map(|&c| {
            let [r, g, b] = rgb(c);
            rerun::Color::from_rgb(r, g, b)
        }))
        .with_radii([(0.05 * CELL_M) as f32])
        .with_draw_order(1.5);
        let texts = rerun::Points2D::new(notes.texts.keys().map(|&(x, y)| cell(x, y)))
            .with_radii([0.0005])
            .with_labels(notes.texts.values().cloned())
            .with_show_labels(true)
            .with_draw_order(3.5);
        let walls = rerun::LineStrips2D::new(
            mouse_wall_segments(notes)
                .into_iter()
                .map(|s| s.map(pt).to_vec()),
        )
        .with_colors([rerun::Color::from_rgb(140, 40, 170)])
        .with_radii([(WALL_M / 4.0) as f32])
        .with_draw_order(2.5);
        for r in [
            self.rec.log("maze/mouse_view/colors", &colors),
            self.rec.log("maze/mouse_view/texts", &texts),
            self.rec.log("maze/mouse_view/walls", &walls),
        ] {
            self.keep(r);
        }
    }

    fn steps(&mut self, t_s: f64, maze: &Maze, map: &StepMap) {
        self.time(t_s);
        let (w, h) = (maze.width(), maze.height());
        let cells: Vec<_> = maze
            .cells()
            .map(|c: Cell| (c, map.get(c)))
            .filter(|&(_, s)| s != UNREACHABLE)
            .collect();
        let top = cells.iter().map(|&(_, s)| s).max().unwrap_or(1).max(1) as f64;
        // One pixel a cell, scaled to the maze (see `begin`), opaque under
        // the walls (the viewer draws images without their alpha): cells
        // the flood reached are shaded from pale blue (near the goal) to
        // pale orange (far), the others white.
        let mut rgba = vec![255u8; w * h * 4];
        for &(c, s) in &cells {
            let k = s as f64 / top;
            let i = (c.y as usize * w + c.x as usize) * 4;
            rgba[i..i + 4].copy_from_slice(&[
                (190.0 + 65.0 * k) as u8,
                (205.0 + 5.0 * k) as u8,
                (255.0 - 90.0 * k) as u8,
                255,
            ]);
        }
        let image = rerun::Image::from_rgba32(rgba, [w as u32, h as u32]).with_draw_order(0.5);
        let r = self.rec.log("maze/step_map", &image);
        self.keep(r);
        // The values, at the cells' centres (readable when zoomed in).
        let centre = |c: Cell| pt(((c.x as f64 + 0.5) * CELL_M, (c.y as f64 + 0.5) * CELL_M));
        let values = rerun::Points2D::new(cells.iter().map(|&(c, _)| centre(c)))
            .with_radii([0.0005])
            .with_labels(cells.iter().map(|&(_, s)| s.to_string()))
            .with_colors([rerun::Color::from_unmultiplied_rgba(0, 0, 0, 0)])
            .with_draw_order(0.6);
        let r = self.rec.log("maze/step_values", &values);
        self.keep(r);
    }

    fn event(&mut self, t_s: f64, event: &Event) {
        match event {
            Event::RunStart(kind) => self.runs.push((t_s, Some(kind))),
            Event::Goal(..) | Event::Touch(..) => self.runs.push((t_s, None)),
            _ => {}
        }
        self.time(t_s);
        let (level, text) = event.describe();
        let level = match level {
            Level::Info => "INFO",
            Level::Warning => "WARN",
            Level::Error => "ERROR",
        };
        let r = self
            .rec
            .log("events", &rerun::TextLog::new(text).with_level(level));
        self.keep(r);
    }

    fn finish(&mut self) -> anyhow::Result<()> {
        self.flush_frames();
        self.rec
            .flush_blocking()
            .map_err(|e| anyhow!("Rerun: {e}"))?;
        self.error.take().map_or(Ok(()), Err)
    }
}
