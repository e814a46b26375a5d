//! A run shown in the Rerun viewer (rerun 0.36 SDK, no analytics): saved
//! to an `.rrd` file, streamed to a spawned viewer, or to one already
//! running, on a `sim_time` timeline.
//!
//! Entities: `maze/walls` (static), `maze/known_walls` (the firmware's map
//! as it grows), `maze/step_map` (coloured cells with their step values),
//! `maze/mouse` (outline and heading), `maze/believed` (the firmware's
//! cell), `maze/trajectory/NNNN` (the path, one strip per simulated
//! second, so that the whole path so far is always drawn), `maze/ir` (the
//! rays coloured by level, hit points), `plots/…` (wheel speeds, step
//! rates, slip, acceleration against μ·g) and `events`. A blueprint opens
//! the viewer on the maze beside the time series.

use std::path::PathBuf;

use anyhow::{Context, anyhow};
use firmware_core::{Cell, Maze, StepMap, UNREACHABLE};
use rerun::blueprint::{Blueprint, Horizontal, Spatial2DView, TimeSeriesView, Vertical};
use rerun::{RecordingStream, RecordingStreamBuilder};

use crate::log::record::{Event, Frame, Level, Recorder, RunInfo, known_wall_segments, level_rgb};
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
    /// The frames of the current simulated second, sent as columns when
    /// it ends: one chunk per entity per second instead of one per frame.
    frames: Vec<Frame>,
    second: u64,
    /// Where the last second's path ended.
    path_end: Option<(f32, f32)>,
    error: Option<anyhow::Error>,
}

/// Frames between two points of the growing path strip.
const PATH_EVERY: usize = 10;

fn c32((r, g, b): (f64, f64, f64)) -> rerun::Color {
    rerun::Color::from_rgb((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8)
}

fn pt((x, y): (f64, f64)) -> (f32, f32) {
    (x as f32, y as f32)
}

fn blueprint() -> Blueprint {
    let maze = Spatial2DView::new("Maze").with_origin("maze");
    let plots = Vertical::new([
        TimeSeriesView::new("Wheel speeds (rad/s)")
            .with_origin("plots/wheel_speed")
            .into(),
        TimeSeriesView::new("Step rates (steps/s)")
            .with_origin("plots/step_rate")
            .into(),
        TimeSeriesView::new("Slip (m/s)")
            .with_origin("plots/slip")
            .into(),
        TimeSeriesView::new("Acceleration / μ·g")
            .with_origin("plots/accel_mu_g")
            .into(),
    ]);
    Blueprint::new(Horizontal::new([maze.into(), plots.into()]).with_column_shares([0.6, 0.4]))
}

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
            second: 0,
            path_end: None,
            error: None,
        })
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

    /// Sends the buffered frames, one column per entity.
    fn flush_frames(&mut self) {
        let frames = std::mem::take(&mut self.frames);
        if frames.is_empty() {
            return;
        }
        let times: Vec<f64> = frames.iter().map(|f| f.t_s).collect();
        self.send_mouse(&frames, &times);
        self.send_path(&frames);
        self.send_ir(&frames, &times);
        self.send_plots(&frames, &times);
    }

    /// The mouse: its outline (closed) and a heading line from the axle,
    /// and the believed position.
    fn send_mouse(&mut self, frames: &[Frame], times: &[f64]) {
        let n = frames.len();
        let mut strips = Vec::with_capacity(2 * n);
        for f in frames {
            let mut outline: Vec<_> = self.outline.iter().map(|&b| pt(f.pose.apply(b))).collect();
            outline.extend(outline.first().copied());
            strips.push(outline);
            strips.push(vec![
                pt((f.pose.x, f.pose.y)),
                pt(f.pose.apply((0.06, 0.0))),
            ]);
        }
        let mouse = rerun::LineStrips2D::new(strips).columns(std::iter::repeat_n(2, n));
        self.send("maze/mouse", times, mouse.map(Iterator::collect));

        let believed =
            rerun::Points2D::new(frames.iter().map(|f| pt((f.believed.x, f.believed.y))))
                .columns(std::iter::repeat_n(1, n));
        self.send("maze/believed", times, believed.map(Iterator::collect));
    }

    /// The path: each tenth frame, the strip of this second so far (from
    /// where the last second's ended), one entity per second so that
    /// earlier seconds stay drawn.
    fn send_path(&mut self, frames: &[Frame]) {
        let n = frames.len();
        let mut path: Vec<(f32, f32)> = self.path_end.into_iter().collect();
        let (mut path_times, mut path_rows) = (Vec::new(), Vec::new());
        for (i, f) in frames.iter().enumerate() {
            path.push(pt((f.pose.x, f.pose.y)));
            if i % PATH_EVERY == PATH_EVERY - 1 || i + 1 == n {
                path_times.push(f.t_s);
                path_rows.push(path.clone());
            }
        }
        self.path_end = path.last().copied();
        let rows = path_rows.len();
        let entity = format!("maze/trajectory/{:04}", self.second);
        let style = rerun::LineStrips2D::update_fields()
            .with_colors([rerun::Color::from_rgb(20, 20, 20)])
            .with_radii([0.001])
            .with_draw_order(3.0);
        let r = self.rec.log_static(entity.as_str(), &style);
        self.keep(r);
        let strips = rerun::LineStrips2D::new(path_rows).columns(std::iter::repeat_n(1, rows));
        self.send(entity, &path_times, strips.map(Iterator::collect));
    }

    /// The IR rays, coloured by level, and the hit points labelled.
    fn send_ir(&mut self, frames: &[Frame], times: &[f64]) {
        let n = frames.len();
        let (mut rays, mut colours) = (Vec::with_capacity(5 * n), Vec::with_capacity(5 * n));
        let (mut hits, mut hit_colours, mut labels, mut per_frame) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::with_capacity(n));
        for f in frames {
            let mut count = 0;
            for (k, r) in f.ir.iter().enumerate() {
                let (s, c) = r.angle.sin_cos();
                let reach = r.hit.unwrap_or(r.range);
                rays.push(vec![
                    pt(r.from),
                    pt((r.from.0 + c * reach, r.from.1 + s * reach)),
                ]);
                let colour = c32(level_rgb(r.code));
                colours.push(colour);
                if let Some(d) = r.hit {
                    hits.push(pt((r.from.0 + c * d, r.from.1 + s * d)));
                    hit_colours.push(colour);
                    let name = self.sensors.get(k).map_or("?", String::as_str);
                    labels.push(format!("{name} {}", r.code));
                    count += 1;
                }
            }
            per_frame.push(count);
        }
        let rays = rerun::LineStrips2D::new(rays)
            .with_colors(colours)
            .columns(std::iter::repeat_n(5, n));
        self.send("maze/ir", times, rays.map(Iterator::collect));
        let hits = rerun::Points2D::new(hits)
            .with_colors(hit_colours)
            .with_labels(labels)
            .columns(per_frame);
        self.send("maze/ir/hits", times, hits.map(Iterator::collect));
    }

    /// The time series: wheel speeds, step rates, slip, acceleration.
    fn send_plots(&mut self, frames: &[Frame], times: &[f64]) {
        let n = frames.len();
        for (entity, value) in [
            (
                "plots/wheel_speed",
                (|f: &Frame| [f.wheels[0].speed_rad_s, f.wheels[1].speed_rad_s])
                    as fn(&Frame) -> [f64; 2],
            ),
            ("plots/step_rate", |f| {
                [f.wheels[0].step_rate, f.wheels[1].step_rate]
            }),
            ("plots/slip", |f| {
                [f.wheels[0].slip_m_s, f.wheels[1].slip_m_s]
            }),
            ("plots/accel_mu_g", |f| [f.lateral_mu_g, f.forward_mu_g]),
        ] {
            let scalars = rerun::Scalars::new(frames.iter().flat_map(value))
                .columns(std::iter::repeat_n(2, n));
            self.send(entity, times, scalars.map(Iterator::collect));
        }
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
        // The styles of the entities sent as columns, once.
        let styles: [(&str, rerun::LineStrips2D); 2] = [
            (
                "maze/mouse",
                rerun::LineStrips2D::update_fields()
                    .with_colors([rerun::Color::from_rgb(30, 100, 255)])
                    .with_radii([0.0015])
                    .with_draw_order(5.0),
            ),
            (
                "maze/ir",
                rerun::LineStrips2D::update_fields()
                    .with_radii([0.0007])
                    .with_draw_order(6.0),
            ),
        ];
        for (entity, style) in styles {
            let r = self.rec.log_static(entity, &style);
            self.keep(r);
        }
        let r = self.rec.log_static(
            "maze/believed",
            &rerun::Points2D::update_fields()
                .with_radii([0.012])
                .with_colors([rerun::Color::from_unmultiplied_rgba(0, 200, 80, 160)])
                .with_draw_order(4.0),
        );
        self.keep(r);
        let r = self.rec.log_static(
            "maze/ir/hits",
            &rerun::Points2D::update_fields()
                .with_radii([0.003])
                .with_draw_order(6.0),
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
        let r = self.rec.log_static(
            "plots/accel_mu_g",
            &rerun::SeriesLines::new().with_names(["lateral", "forward"]),
        );
        self.keep(r);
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
        let second = f.t_s.floor() as u64;
        if second != self.second {
            self.flush_frames();
            self.second = second;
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

    fn steps(&mut self, t_s: f64, maze: &Maze, map: &StepMap) {
        self.time(t_s);
        let cells: Vec<_> = maze
            .cells()
            .map(|c: Cell| (c, map.get(c)))
            .filter(|&(_, s)| s != UNREACHABLE)
            .collect();
        let top = cells.iter().map(|&(_, s)| s).max().unwrap_or(1).max(1) as f64;
        let centre = |c: Cell| pt(((c.x as f64 + 0.5) * CELL_M, (c.y as f64 + 0.5) * CELL_M));
        let boxes = rerun::Boxes2D::from_centers_and_half_sizes(
            cells.iter().map(|&(c, _)| centre(c)),
            cells
                .iter()
                .map(|_| ((CELL_M * 0.45) as f32, (CELL_M * 0.45) as f32)),
        )
        .with_colors(cells.iter().map(|&(_, s)| {
            let k = s as f64 / top;
            rerun::Color::from_unmultiplied_rgba(
                (60.0 + 190.0 * k) as u8,
                (200.0 - 120.0 * k) as u8,
                (255.0 - 200.0 * k) as u8,
                70,
            )
        }))
        .with_labels(cells.iter().map(|&(_, s)| s.to_string()))
        .with_draw_order(0.5);
        let r = self.rec.log("maze/step_map", &boxes);
        self.keep(r);
    }

    fn event(&mut self, t_s: f64, event: &Event) {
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
