//! A chunk of frames sent to Rerun as columns, one chunk per entity: the
//! mouse, its believed cell, the path by kind of run, the IR rays, the
//! time series.

use super::{
    PATH_EVERY, RUN_COLOURS, RUN_NAMES, RerunLog, Rows, TRAJECTORY_RADIUS_M, c32, pt, run_kind,
};
use crate::log::record::{Frame, level_rgb};
use crate::physics::world::CELL_M;

impl RerunLog {
    /// Sends the buffered frames, one column per entity.
    pub(super) fn flush_frames(&mut self) {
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
        let body = rerun::Points2D::new(frames.iter().map(|f| pt((f.pose.x, f.pose.y))))
            .columns(std::iter::repeat_n(1, n));
        self.send("maze/mouse/body", times, body.map(Iterator::collect));

        // The believed cell, only when it changes (at the firmware's decisions).
        let (mut at, mut centres) = (Vec::new(), Vec::new());
        for f in frames {
            let c = pt((f.believed.x, f.believed.y));
            if self.believed != Some(c) {
                self.believed = Some(c);
                at.push(f.t_s);
                centres.push(c);
            }
        }
        if !at.is_empty() {
            let half = (CELL_M * 0.42) as f32;
            let k = centres.len();
            let cells = rerun::Boxes2D::from_centers_and_half_sizes(centres, vec![(half, half); k])
                .columns(std::iter::repeat_n(1, k));
            self.send("maze/believed", &at, cells.map(Iterator::collect));
        }
    }

    /// The path: each tenth frame, the strip of this chunk so far (from
    /// where the last chunk's ended), one entity per chunk so that earlier
    /// chunks stay drawn.
    fn send_path(&mut self, frames: &[Frame]) {
        let n = frames.len();
        // The chunk's path as stretches of one run each (a stretch starts
        // where the one before it ended), an entity a kind of run drawn in
        // the order grey, blue, orange, so that a fast run lies on top.
        let mut stretches: Vec<(usize, Vec<(f32, f32)>)> = Vec::new();
        let mut last = self.path_end;
        let mut rows: [Rows; 3] = Default::default();
        for (i, f) in frames.iter().enumerate() {
            let kind = run_kind(self.run_at(f.t_s));
            let p = pt((f.pose.x, f.pose.y));
            match stretches.last_mut() {
                Some((k, points)) if *k == kind => points.push(p),
                _ => stretches.push((kind, last.into_iter().chain([p]).collect())),
            }
            last = Some(p);
            if i % PATH_EVERY == PATH_EVERY - 1 || i + 1 == n {
                for (k, r) in rows.iter_mut().enumerate() {
                    let mine: Vec<_> = stretches.iter().filter(|s| s.0 == k).collect();
                    if !mine.is_empty() {
                        r.times.push(f.t_s);
                        r.per_row.push(mine.len());
                        r.strips.extend(mine.into_iter().map(|s| s.1.clone()));
                    }
                }
            }
        }
        self.path_end = last;
        // The runs before this chunk are no longer needed.
        let end = frames.last().map_or(0.0, |f| f.t_s);
        let keep = self.runs.iter().rposition(|&(t, _)| t <= end).unwrap_or(0);
        self.runs.drain(..keep);
        for (k, r) in rows.into_iter().enumerate() {
            if r.times.is_empty() {
                continue;
            }
            let entity = format!("maze/trajectory/{}/{:04}", RUN_NAMES[k], self.chunk);
            let style = rerun::LineStrips2D::update_fields()
                .with_colors([{
                    let (r, g, b) = RUN_COLOURS[k];
                    rerun::Color::from_rgb(r, g, b)
                }])
                .with_radii([TRAJECTORY_RADIUS_M])
                .with_draw_order(3.0 + 0.1 * k as f32);
            let res = self.rec.log_static(entity.as_str(), &style);
            self.keep(res);
            let strips = rerun::LineStrips2D::new(r.strips).columns(r.per_row);
            self.send(entity, &r.times, strips.map(Iterator::collect));
        }
    }

    /// The timed run under way at `t_s` (from the events).
    fn run_at(&self, t_s: f64) -> Option<&'static str> {
        self.runs
            .iter()
            .rev()
            .find(|&&(t, _)| t <= t_s)
            .and_then(|&(_, run)| run)
    }

    /// The IR rays and their hit points, coloured by the code reported
    /// (no labels over the mouse: the codes are in the Sensors tab).
    fn send_ir(&mut self, frames: &[Frame], times: &[f64]) {
        let n = frames.len();
        let (mut rays, mut colours) = (Vec::with_capacity(5 * n), Vec::with_capacity(5 * n));
        let (mut hits, mut hit_colours, mut per_frame) =
            (Vec::new(), Vec::new(), Vec::with_capacity(n));
        for f in frames {
            let mut count = 0;
            for r in &f.ir {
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
            ("plots/accel_raw_mu_g", |f| [f.raw_mu_g.0, f.raw_mu_g.1]),
        ] {
            let scalars = rerun::Scalars::new(frames.iter().flat_map(value))
                .columns(std::iter::repeat_n(2, n));
            self.send(entity, times, scalars.map(Iterator::collect));
        }
        let codes = rerun::Scalars::new(
            frames
                .iter()
                .flat_map(|f| f.ir.iter().map(|r| r.code as f64)),
        )
        .columns(std::iter::repeat_n(5, n));
        self.send("plots/ir_code", times, codes.map(Iterator::collect));
    }
}
