//! The real-time benchmark: the closed loop (physics, tyres, steppers, IR,
//! firmware) against bare rapier stepping of the same world with the same
//! ray casts, the body replayed along the closed loop's path.

use std::time::Instant;

use serde::Serialize;

use crate::scene::Loaded;
use crate::twin::{self, TwinError};
use crate::world::{World, cell_pose};

/// Wall-clock cost of one scene, closed loop and bare.
#[derive(Clone, Debug, Serialize)]
pub struct Realtime {
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Host time of the closed loop, s.
    pub closed_loop_s: f64,
    /// Host time of bare rapier steps and ray casts, s.
    pub bare_s: f64,
}

impl Realtime {
    /// Simulated seconds per host second, closed loop.
    pub fn closed_factor(&self) -> f64 {
        self.simulated_s / self.closed_loop_s
    }

    /// Simulated seconds per host second, bare rapier.
    pub fn bare_factor(&self) -> f64 {
        self.simulated_s / self.bare_s
    }

    /// Closed-loop cost over bare rapier's.
    pub fn overhead(&self) -> f64 {
        self.closed_loop_s / self.bare_s
    }
}

/// Times one scene both ways.
pub fn realtime(loaded: &Loaded) -> Result<Realtime, TwinError> {
    let t0 = Instant::now();
    let report = twin::run(loaded)?;
    let closed_loop_s = t0.elapsed().as_secs_f64();

    let (file, robot, scene) = (&loaded.maze, &loaded.robot, &loaded.scene);
    let dt = 1.0 / scene.physics_hz;
    let steps = (report.maze_time_s * scene.physics_hz).round() as usize;
    let start = cell_pose(file.start, file.start_heading());
    let mut world = World::new(Some(file), robot, start, dt);
    let ir_every = robot.ir.period_us as f64 * 1e-6;
    let rays: Vec<_> = robot
        .ir
        .sensors
        .iter()
        .map(|s| {
            (
                (s.at_mm.0 / 1000.0, s.at_mm.1 / 1000.0),
                s.angle_deg.to_radians(),
                s.range_mm / 1000.0,
            )
        })
        .collect();
    let per_sample = report.trajectory.len().max(1) as f64 / steps.max(1) as f64;
    let t1 = Instant::now();
    let mut next_ir = 0.0;
    let mut hits = 0usize;
    for i in 0..steps {
        let at = ((i as f64 * per_sample) as usize).min(report.trajectory.len().saturating_sub(1));
        let pose = report.trajectory.get(at).copied().unwrap_or(start);
        world.place(pose);
        world.step();
        let t = (i + 1) as f64 * dt;
        while next_ir <= t {
            for &(from, angle, range) in &rays {
                hits += world
                    .ray(pose.apply(from), pose.heading + angle, range)
                    .is_some() as usize;
            }
            next_ir += ir_every;
        }
    }
    std::hint::black_box(hits);
    Ok(Realtime {
        simulated_s: report.maze_time_s,
        closed_loop_s,
        bare_s: t1.elapsed().as_secs_f64(),
    })
}
