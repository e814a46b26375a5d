//! The real-time benchmark: the closed loop (physics, tyres, steppers, IR,
//! firmware) against bare rapier stepping of the same world with the same
//! ray casts, the body replayed along the closed loop's path.

use std::path::Path;

use serde::Serialize;

use crate::log::mcap::McapLog;
use crate::log::record::Recorder;
use crate::log::rerun::{RerunLog, Sink};
use crate::physics::ir::IrSensors;
use crate::physics::world::{Pose, World, cell_pose};
use crate::scene::Loaded;
use crate::twin::{self, Options, TwinReport};

/// The CPU time this process has used, s: all its threads, and none of
/// the time a virtual machine's host takes the core away (steal), which on
/// a shared host varies from run to run by more than the effects measured.
struct CpuClock(f64);

impl CpuClock {
    fn read() -> f64 {
        let mut t = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: clock_gettime writes one timespec through a valid pointer.
        let ok = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) } == 0;
        if ok {
            t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
        } else {
            f64::NAN
        }
    }

    fn now() -> CpuClock {
        CpuClock(Self::read())
    }

    fn elapsed(&self) -> f64 {
        Self::read() - self.0
    }
}

/// CPU cost of one scene, closed loop and bare.
#[derive(Clone, Debug, Serialize)]
pub struct Realtime {
    /// Simulated time, s.
    pub simulated_s: f64,
    /// CPU time of the closed loop, s.
    pub closed_loop_s: f64,
    /// CPU time of bare rapier steps and ray casts, s.
    pub bare_s: f64,
    /// CPU time of the closed loop logging to MCAP, s.
    pub mcap_s: f64,
    /// CPU time of the closed loop logging to a Rerun file (all threads), s.
    pub rerun_s: f64,
    /// CPU time of the closed loop logging to both, s.
    pub logged_s: f64,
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

    /// Cost of the closed loop with both logs on over the loop without.
    pub fn logging_cost(&self) -> f64 {
        self.logged_s / self.closed_loop_s
    }
}

/// CPU time of one closed-loop run writing to the logs `(mcap, rerun)`
/// asks for (into `dir`), up to the logs' last byte.
fn logged_run(
    loaded: &Loaded,
    dir: &Path,
    (mcap, rerun): (bool, bool),
) -> anyhow::Result<(f64, f64)> {
    let mut mcap = mcap
        .then(|| McapLog::create(&dir.join("bench.mcap")))
        .transpose()?;
    let mut rerun = rerun
        .then(|| RerunLog::new(&[Sink::File(dir.join("bench.rrd"))]))
        .transpose()?;
    let t0 = CpuClock::now();
    let mut recorders: Vec<&mut dyn Recorder> = Vec::new();
    if let Some(m) = mcap.as_mut() {
        recorders.push(m);
    }
    if let Some(r) = rerun.as_mut() {
        recorders.push(r);
    }
    let report = twin::run_with(
        loaded,
        Options {
            recorders,
            ..Options::default()
        },
    )?;
    if let Some(m) = mcap.as_mut() {
        m.finish()?;
    }
    if let Some(r) = rerun.as_mut() {
        r.finish()?;
    }
    let host = t0.elapsed();
    // The recording's threads end with it, before the next timing.
    drop(rerun);
    Ok((host, report.maze_time_s))
}

/// CPU time of bare rapier stepping the same world with the same ray
/// casts, the body driven along the closed loop's path: at each step its
/// velocity is set to reach the path's next point, so rapier integrates
/// and collides a moving body as in the closed loop.
fn bare_run(loaded: &Loaded, report: &TwinReport) -> f64 {
    let (file, robot, scene) = (&loaded.maze, &loaded.robot, &loaded.scene);
    let dt = 1.0 / scene.physics_hz;
    let steps = (report.maze_time_s * scene.physics_hz).round() as usize;
    let start = cell_pose(file.start, file.start_heading());
    let mut world = World::new(Some(file), robot, start, dt);
    let ir_every = robot.ir.period_us as f64 * 1e-6;
    let ir = IrSensors::new(&robot.ir, 0.0);
    let path = &report.trajectory;
    // The path's samples are 10 ms apart, the first (the start) at 0.
    let target = |t: f64| {
        let k = t / 0.01;
        let i = (k.floor().max(0.0) as usize).min(path.len().saturating_sub(1));
        let (a, b) = (
            path.get(i).copied().unwrap_or(start),
            path.get(i + 1).copied(),
        );
        let Some(b) = b else { return a };
        let f = (k - i as f64).clamp(0.0, 1.0);
        let turn = (b.heading - a.heading + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        Pose {
            x: a.x + f * (b.x - a.x),
            y: a.y + f * (b.y - a.y),
            heading: a.heading + f * turn,
        }
    };
    let t1 = CpuClock::now();
    let mut next_ir = 0.0;
    let mut hits = 0usize;
    let mut pose = start;
    for i in 0..steps {
        let t = (i + 1) as f64 * dt;
        let next = target(t);
        let turn = (next.heading - pose.heading + std::f64::consts::PI)
            .rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        world.drive(((next.x - pose.x) / dt, (next.y - pose.y) / dt), turn / dt);
        world.step();
        pose = world.pose();
        while next_ir <= t {
            for (from, dir, range) in ir.beams(pose) {
                hits += world.ray(from, dir, range).is_some() as usize;
            }
            next_ir += ir_every;
        }
    }
    std::hint::black_box(hits);
    t1.elapsed()
}

/// Times one scene five ways, in turn, `repeats` times, keeping each
/// way's fastest: the closed loop, bare rapier, and the closed loop
/// writing MCAP, a Rerun file, and both (into `log_dir`). Taking turns and
/// the fastest of each keeps a busy host from tilting the ratios.
pub fn realtime(loaded: &Loaded, log_dir: &Path, repeats: usize) -> anyhow::Result<Realtime> {
    let mut best = [f64::INFINITY; 5];
    let mut simulated_s = 0.0;
    for _ in 0..repeats.max(1) {
        let t0 = CpuClock::now();
        let report = twin::run(loaded)?;
        best[0] = best[0].min(t0.elapsed());
        simulated_s = report.maze_time_s;
        best[1] = best[1].min(bare_run(loaded, &report));
        for (k, logs) in [(true, false), (false, true), (true, true)]
            .into_iter()
            .enumerate()
        {
            let (host, simulated) = logged_run(loaded, log_dir, logs)?;
            anyhow::ensure!(
                simulated == simulated_s,
                "a logged run differs from the unlogged one"
            );
            best[2 + k] = best[2 + k].min(host);
        }
    }
    Ok(Realtime {
        simulated_s,
        closed_loop_s: best[0],
        bare_s: best[1],
        mcap_s: best[2],
        rerun_s: best[3],
        logged_s: best[4],
    })
}
