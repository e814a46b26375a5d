//! The physics twin: the unchanged firmware on a simulated board, the mouse
//! in a rapier maze, and a judge that times the runs.
//!
//! The clock is discrete-event on the motor timers' ticks (50 MHz on the
//! thesis board): each motor's compare match fires the firmware's timer
//! interrupt at exactly the tick it programmed, the IR sample interrupt
//! fires once per sample period, and the main loop runs after every
//! interrupt. Physics steps at a fixed rate between events; the rotors are
//! integrated up to each step pulse (and each physics step) so that every
//! pulse lands on its tick.

use firmware_core::{
    Board, Cell, Dir, Firmware, Motor, Outcome, RouteKind, RunState, Side, Tables,
};
use std::sync::atomic::{AtomicBool, Ordering};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::fault::{Injected, Injector};
use crate::grid::search_config;
use crate::ir::{IrSensors, Reading};
use crate::mouse::Mouse;
use crate::record::{Event, Frame, Recorder, RunInfo};
use crate::scene::Loaded;
use crate::world::{CELL_M, Pose, WALL_M, cell_pose};

/// Longest the mouse may press on a wall before it counts as a crash, s.
const CRASH_CONTACT_S: f64 = 0.1;
/// Longest the mouse may stand still while the firmware drives, s.
const STUCK_S: f64 = 3.0;
/// Farthest the mouse may be from where the firmware believes it is when
/// it decides before the twin reports it mislocalised, m.
const LOST_M: f64 = 0.045;
/// How long the handler's touch takes (pick up, set down, start key), s.
const TOUCH_S: f64 = 5.0;
/// Below this speed (and a yaw rate that moves the chassis' corners as
/// little) the mouse is at rest, m/s.
const REST_M_S: f64 = 0.001;
/// How long the mouse must stay so slow to be at rest, s.
const REST_S: f64 = 0.05;

/// Why a twin run could not start.
#[derive(Debug, thiserror::Error)]
pub enum TwinError {
    /// The maze has unknown walls or the firmware refused it.
    #[error("{0}")]
    Maze(String),
}

/// One timed run (start cell left to goal cell entered).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct RunReport {
    /// "search" or "fast".
    pub kind: &'static str,
    /// When the mouse left the start cell, s since the start key.
    pub start_s: f64,
    /// Run time, s.
    pub time_s: f64,
    /// Cells entered.
    pub cells: u32,
    /// 90° turns (a 180° turn counts 2).
    pub turns: u32,
    /// IEEE score: run time + maze time (to the run's end) / 30, less 10 s
    /// when the mouse was never touched before the run.
    pub score_s: f64,
    /// Whether the handler had touched the mouse before the run (it then
    /// has no 10 s bonus).
    pub touched: bool,
    /// Wall contacts begun during the run.
    pub contacts: u32,
    /// Motor steps lost during the run.
    pub lost_steps: u64,
    /// Largest tyre slip speed, m/s.
    pub peak_slip_m_s: f64,
    /// Largest lateral acceleration (10 ms mean) over μ·g.
    pub peak_lateral_mu_g: f64,
}

/// Everything one competition in the twin measured.
#[derive(Clone, Debug, Serialize)]
pub struct TwinReport {
    /// The maze.
    pub maze: String,
    /// The robot.
    pub robot: String,
    /// The strategy.
    pub algorithm: &'static str,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// How the firmware's search ended ("solved", "no path", "stuck"), if it did.
    pub outcome: Option<&'static str>,
    /// The timed runs in order.
    pub runs: Vec<RunReport>,
    /// Simulated time from the start key to the end, s.
    pub maze_time_s: f64,
    /// Wall contacts in all.
    pub contacts: u32,
    /// Steps lost in all.
    pub lost_steps: u64,
    /// Largest tyre slip speed, m/s.
    pub peak_slip_m_s: f64,
    /// Largest lateral acceleration (10 ms mean) over μ·g.
    pub peak_lateral_mu_g: f64,
    /// Sides the firmware's map records differently from the real maze.
    pub map_errors: u32,
    /// Times the handler touched the mouse (put it back at the start).
    pub touches: u32,
    /// When the mouse was first farther than 45 mm from where the firmware
    /// believed it was, s (it may have recovered since).
    pub mislocalised_s: Option<f64>,
    /// What the scene's faults injected.
    pub injected: Injected,
    /// Whether every fast run drove the cells of the brain's fast-run plan.
    pub fast_path_followed: Option<bool>,
    /// Why the competition failed, if it did.
    pub failure: Option<String>,
    /// Best run score, s.
    pub best_score_s: Option<f64>,
    /// Axle positions (x, y, heading): the start, then every 10 ms; for
    /// pictures and logs.
    #[serde(skip)]
    pub trajectory: Vec<Pose>,
    /// The firmware's map of the maze at the end.
    #[serde(skip)]
    pub known_walls: firmware_core::Maze,
}

impl TwinReport {
    /// Whether the competition went as a user expects: no failure, the
    /// maze solved, a fast run made on the planned path.
    pub fn ok(&self) -> bool {
        self.failure.is_none()
    }
}

/// The board side: step pulses to the rotors (through the drivers'
/// faults), timers on the event clock.
struct Hw<'m> {
    mouse: &'m mut Mouse,
    faults: Injector,
    due: [Option<u64>; 2],
    now: u64,
    hz: f64,
    ticks_per_ms: u64,
}

impl Board for Hw<'_> {
    fn pulse(&mut self, motor: Motor, forward: bool) {
        // The rotors are integrated up to each pulse, so that it lands on
        // its tick; between pulses nothing changes what drives them.
        let t = self.now as f64 / self.hz;
        self.mouse.advance_rotors(t);
        if !self.faults.drops(motor, t) {
            self.mouse.pulse(motor, forward);
        }
    }
    fn arm(&mut self, motor: Motor, counts: Option<u32>) {
        self.due[motor as usize] = counts.map(|c| self.now + c.max(1) as u64);
    }
    fn millis(&self) -> u32 {
        (self.now / self.ticks_per_ms) as u32
    }
}

/// Timing and scoring as the judges do it, from the true pose.
#[derive(Default)]
struct Judge {
    cell: Option<Cell>,
    heading_q: i64,
    current: Option<RunReport>,
    runs: Vec<RunReport>,
    lateral_window: std::collections::VecDeque<f64>,
    contacts: u32,
    lost_at_start: u64,
    touches: u32,
}

impl Judge {
    /// The quarter (0..4) the heading is within 30° of, if any: a turn
    /// counts once the mouse has come within 30° of its new heading.
    fn quarter(heading: f64) -> Option<i64> {
        let q = heading / std::f64::consts::FRAC_PI_2;
        let r = q.round();
        ((q - r).abs() < 1.0 / 3.0).then(|| (r as i64).rem_euclid(4))
    }
}

/// The IR interrupt at rest before the start key (from power-up, or while
/// the handler sets the mouse down) at time `t_s`: the firmware then has a
/// full vote of samples. Returns the last readings; the faults begun go to
/// `events` when the run is logged.
fn sample_at_rest(
    fw: &mut Firmware,
    hw: &mut Hw,
    ir: &IrSensors,
    rng: &mut ChaCha8Rng,
    t_s: f64,
    events: Option<&mut Vec<(f64, Event)>>,
) -> [Reading; 5] {
    let mut events = events;
    let mut readings = [Reading::default(); 5];
    for _ in 0..16 {
        readings = ir.sample(&hw.mouse.world, hw.mouse.pose(), rng);
        let begun = hw.faults.corrupt(t_s, &mut readings);
        if let Some(events) = events.as_deref_mut() {
            events.extend(begun.into_iter().map(|what| (t_s, Event::Fault(what))));
        }
        fw.on_sensors(readings.map(|r| r.code));
    }
    readings
}

/// The run state as reports name it.
pub fn state_name(s: RunState) -> &'static str {
    match s {
        RunState::Idle => "before the start",
        RunState::Search => "in the search run",
        RunState::Homing => "stopping at the start",
        RunState::FastRun => "in a fast run",
        RunState::Returning => "on the way home",
        RunState::Done => "after the runs",
    }
}

/// The cells a fast run's plan drives, the start first, planned on a copy
/// of the brain as it stood before the run.
fn planned_cells(brain: &firmware_core::Brain, limits: &firmware_core::MotionLimits) -> Vec<Cell> {
    let mut probe = brain.clone();
    let limits = *limits;
    let mut cells = vec![probe.position()];
    if probe.plan_fast_run(RouteKind::LeastTime, &limits).is_none() {
        return cells;
    }
    let mut heading = probe.heading();
    let maze = probe.maze().clone();
    while let Some(mv) = probe.next_fast_move(RouteKind::LeastTime, &limits) {
        heading = heading.turn(mv.turn);
        for _ in 0..mv.cells {
            match maze.neighbour(*cells.last().expect("not empty"), heading) {
                Some(c) => cells.push(c),
                None => return cells,
            }
        }
    }
    cells
}

/// How to run the twin.
#[derive(Default)]
pub struct Options<'a> {
    /// Print, at each decision, where the mouse is against where the
    /// firmware believes it is (to standard error).
    pub trace: bool,
    /// Logs to write the run to.
    pub recorders: Vec<&'a mut dyn Recorder>,
    /// Set (by a Ctrl-C handler, say) to end the run early; the report
    /// then fails with "interrupted" and the logs are still finished.
    pub stop: Option<&'a AtomicBool>,
}

/// Runs the scene's competition in the physics twin.
pub fn run(loaded: &Loaded) -> Result<TwinReport, TwinError> {
    run_with(loaded, Options::default())
}

/// [`run`] with options.
pub fn run_with(loaded: &Loaded, mut options: Options) -> Result<TwinReport, TwinError> {
    let (file, robot, scene) = (&loaded.maze, &loaded.robot, &loaded.scene);
    if let Some(c) = file.maze.cells().find(|&c| !file.maze.is_fully_known(c)) {
        return Err(TwinError::Maze(format!(
            "{}: cell ({}, {}) has unknown walls; the twin needs a fully known maze",
            file.name, c.x, c.y
        )));
    }
    let cfg = robot.firmware_config(
        (CELL_M * 1000.0) as u32,
        WALL_M * 1000.0,
        (scene.search_runs, scene.fast_runs),
        scene.time_limit_s,
    );
    let tables = Tables::new(&cfg);
    let mut fw =
        Firmware::new(cfg, &tables, &search_config(file, loaded.strategy)).map_err(|e| {
            TwinError::Maze(format!(
                "{}: the firmware cannot use this maze: {e:?}",
                file.name
            ))
        })?;

    let dt = 1.0 / scene.physics_hz;
    let f = robot.timer_hz as u64;
    let phys_ticks = (f as f64 * dt).round().max(1.0) as u64;
    let ir_ticks = (f * robot.ir.period_us as u64 / 1_000_000).max(1);
    let mut pose = cell_pose(file.start, file.start_heading());
    let (along, across, turn) = scene.start_error;
    (pose.x, pose.y) = pose.apply((along / 1000.0, across / 1000.0));
    pose.heading += turn.to_radians();
    let mut mouse = Mouse::new(Some(file), robot, pose, dt);
    let ir = IrSensors::new(&robot.ir, scene.faults.ir_noise_mm);
    let mut rng = ChaCha8Rng::seed_from_u64(scene.seed);
    let mu_g = robot.tyre_mu * crate::robot::G;

    let mut judge = Judge {
        cell: Some(file.start),
        heading_q: Judge::quarter(pose.heading).unwrap_or(0),
        ..Judge::default()
    };
    let mut report = TwinReport {
        maze: file.name.clone(),
        robot: robot.name.clone(),
        algorithm: loaded.strategy.name(),
        seed: scene.seed,
        outcome: None,
        runs: Vec::new(),
        maze_time_s: 0.0,
        contacts: 0,
        lost_steps: 0,
        peak_slip_m_s: 0.0,
        peak_lateral_mu_g: 0.0,
        map_errors: 0,
        touches: 0,
        mislocalised_s: None,
        injected: Injected::default(),
        fast_path_followed: None,
        failure: None,
        best_score_s: None,
        trajectory: Vec::new(),
        known_walls: fw.brain().maze().clone(),
    };

    let mut hw = Hw {
        mouse: &mut mouse,
        faults: Injector::new(&scene.faults, robot, scene.seed),
        due: [None; 2],
        now: 0,
        hz: f as f64,
        ticks_per_ms: (f / 1000).max(1),
    };
    let logging = !options.recorders.is_empty();
    if logging {
        let info = RunInfo::new(
            loaded.path.display().to_string(),
            robot.name.clone(),
            scene.seed,
            file,
            robot,
        );
        for r in options.recorders.iter_mut() {
            r.begin(&info);
        }
    }
    let mut logged_walls: Option<firmware_core::Maze> = None;
    let mut logged_steps: Option<firmware_core::StepMap> = None;
    let mut logged_lost = 0u64;
    let mut events: Vec<(f64, Event)> = Vec::new();
    let start_pose = pose;
    let mut last_ir = sample_at_rest(
        &mut fw,
        &mut hw,
        &ir,
        &mut rng,
        0.0,
        logging.then_some(&mut events),
    );
    fw.start(&mut hw);
    fw.poll(&mut hw);

    let limit_ticks = (scene.time_limit_s * f as f64) as u64;
    let mut next_ir = ir_ticks;
    let mut step_index = 0u64;
    let mut touching_since: Option<f64> = None;
    let mut still_since = (0.0, pose);
    let mut believed = (fw.brain().position(), fw.brain().heading());
    let mut plan: Option<(Vec<Cell>, Vec<Cell>)> = None;
    let mut last_state = fw.state();
    let mut history = std::collections::VecDeque::new();
    let mut before_fast: Option<firmware_core::Brain> = None;

    report.trajectory.push(pose);
    // Once the firmware is done the mouse is watched until it is at rest.
    let mut at_rest = false;
    let mut still_for: Option<f64> = None;
    while !at_rest && report.failure.is_none() {
        let end = hw.now - hw.now % phys_ticks + phys_ticks;
        loop {
            let next = [hw.due[0], hw.due[1], Some(next_ir)]
                .into_iter()
                .flatten()
                .min()
                .expect("the IR clock always runs");
            if next > end {
                break;
            }
            hw.now = next;
            for motor in [Motor::Left, Motor::Right] {
                if hw.due[motor as usize] == Some(next) {
                    hw.due[motor as usize] = None;
                    fw.on_timer(motor, &mut hw);
                }
            }
            if next_ir == next {
                let p = hw.mouse.pose();
                let mut readings = ir.sample(&hw.mouse.world, p, &mut rng);
                let t = next as f64 / f as f64;
                for what in hw.faults.corrupt(t, &mut readings) {
                    if logging {
                        events.push((t, Event::Fault(what)));
                    }
                }
                fw.on_sensors(readings.map(|r| r.code));
                last_ir = readings;
                next_ir += ir_ticks;
            }
            fw.poll(&mut hw);
        }
        hw.now = end;
        hw.mouse.advance_rotors(end as f64 / f as f64);
        hw.mouse.set_grip(hw.faults.grip(end as f64 / f as f64));
        let sample = hw.mouse.step();
        step_index += 1;
        let t = end as f64 / f as f64;
        let p = hw.mouse.pose();
        // Acceleration over μ·g, as a 10 ms mean.
        let window = (scene.physics_hz / 100.0).round().max(1.0) as usize;
        judge.lateral_window.push_back(sample.lateral);
        if judge.lateral_window.len() > window {
            judge.lateral_window.pop_front();
        }
        let lateral =
            (judge.lateral_window.iter().sum::<f64>() / judge.lateral_window.len() as f64).abs()
                / mu_g;

        let frame_due = step_index.is_multiple_of((scene.physics_hz as u64 / 100).max(1));
        if frame_due {
            report.trajectory.push(p);
        }
        if frame_due && logging {
            let brain = fw.brain();
            let mut wheels = hw.mouse.wheels();
            for (w, slip) in wheels.iter_mut().zip(sample.slip) {
                w.slip_m_s = slip;
            }
            let frame = Frame {
                t_s: t,
                pose: p,
                believed: cell_pose(brain.position(), brain.heading()),
                wheels,
                lateral_mu_g: lateral,
                forward_mu_g: sample.forward / mu_g,
                ir: last_ir,
            };
            let lost = hw.mouse.lost_steps();
            if lost > logged_lost {
                events.push((t, Event::LostSteps(lost - logged_lost)));
                logged_lost = lost;
            }
            let walls_changed = logged_walls.as_ref() != Some(brain.maze());
            let steps_changed = logged_steps.as_ref() != Some(brain.step_map());
            for r in options.recorders.iter_mut() {
                r.frame(&frame);
                if walls_changed {
                    r.walls(t, brain.maze());
                }
                if steps_changed {
                    r.steps(t, brain.maze(), brain.step_map());
                }
                for (at, e) in &events {
                    r.event(*at, e);
                }
            }
            events.clear();
            if walls_changed {
                logged_walls = Some(brain.maze().clone());
            }
            if steps_changed {
                logged_steps = Some(brain.step_map().clone());
            }
        }
        let slip = sample.slip[0].max(sample.slip[1]);
        report.peak_slip_m_s = report.peak_slip_m_s.max(slip);
        report.peak_lateral_mu_g = report.peak_lateral_mu_g.max(lateral);

        // What makes the handler touch the mouse, or else ends the
        // competition: a crash or a stall.
        let mut trouble = None;
        // Wall contacts.
        let touching = hw.mouse.world.touching();
        match (touching, touching_since) {
            (true, None) => {
                touching_since = Some(t);
                if logging {
                    events.push((t, Event::Contact));
                }
                judge.contacts += 1;
                if let Some(run) = &mut judge.current {
                    run.contacts += 1;
                }
            }
            (true, Some(since)) if t - since > CRASH_CONTACT_S => {
                trouble = Some(format!(
                    "crash: pressed on a wall for over {CRASH_CONTACT_S} s at ({:.3}, {:.3}) m, t = {t:.2} s, {}",
                    p.x,
                    p.y,
                    state_name(fw.state())
                ));
            }
            (false, _) => touching_since = None,
            _ => {}
        }

        // Stuck: standing still while the firmware drives.
        let moved = ((p.x - still_since.1.x).powi(2) + (p.y - still_since.1.y).powi(2)).sqrt();
        if moved > 0.005 || (p.heading - still_since.1.heading).abs() > 0.05 {
            still_since = (t, p);
        } else if t - still_since.0 > STUCK_S {
            trouble = Some(format!(
                "stuck at ({:.3}, {:.3}) m, t = {t:.2} s, {}",
                p.x,
                p.y,
                state_name(fw.state())
            ));
        }

        // Lost: a decision is taken on entering the cell the brain was in,
        // which the mouse should then be entering.
        let now_believed = (fw.brain().position(), fw.brain().heading());
        // In a fast run the brain has planned a move ahead: the mouse is
        // entering the cell it believed in two decisions ago.
        if fw.state() != last_state {
            history.clear();
        }
        if matches!(fw.state(), RunState::Search | RunState::FastRun) && now_believed != believed {
            history.push_back(believed);
            believed = now_believed;
            let back = if fw.state() == RunState::FastRun {
                2
            } else {
                1
            };
            let entering = (history.len() >= back).then(|| history[history.len() - back]);
            if history.len() > 2 {
                history.pop_front();
            }
            let Some((cell, heading)) = entering else {
                continue;
            };
            let edge = cell_pose(cell, heading).apply((-CELL_M / 2.0, 0.0));
            let off = ((p.x - edge.0).powi(2) + (p.y - edge.1).powi(2)).sqrt();
            if options.trace {
                let (s, c) = p.heading.sin_cos();
                let along = (p.x - edge.0) * c + (p.y - edge.1) * s;
                let across = -(p.x - edge.0) * s + (p.y - edge.1) * c;
                let wrong: Vec<_> = Dir::ALL
                    .iter()
                    .filter(|&&d| {
                        let k = fw.brain().maze().side(cell, d);
                        k != Side::Unknown && k != file.maze.side(cell, d)
                    })
                    .collect();
                eprintln!(
                    "t={t:.2} cell=({},{}) {:?} along={:+.1} across={:+.1} heading_err={:+.2}° wrong={wrong:?}",
                    cell.x,
                    cell.y,
                    heading,
                    along * 1000.0,
                    across * 1000.0,
                    (p.heading - cell_pose(cell, heading).heading)
                        .sin()
                        .asin()
                        .to_degrees()
                );
            }
            // Not a failure in itself: the firmware may notice and stop, or
            // find its way again.
            if off > LOST_M {
                report.mislocalised_s.get_or_insert(t);
                if logging {
                    events.push((t, Event::Mislocalised(off * 1000.0)));
                }
            }
        }

        // Fast-run plan against the cells driven.
        // The brain does not change while the mouse stops and turns at the
        // start: one copy on entering that state serves the next fast run.
        if fw.state() == RunState::Homing && last_state != RunState::Homing {
            before_fast = Some(fw.brain().clone());
        }
        if fw.state() != last_state {
            if fw.state() == RunState::FastRun
                && let Some(before) = &before_fast
            {
                plan = Some((planned_cells(before, fw.limits()), Vec::new()));
            }
            if last_state == RunState::FastRun
                && let Some((want, got)) = plan.take()
            {
                if options.trace && want != got {
                    eprintln!("planned {want:?}\ndriven  {got:?}");
                }
                let followed = report.fast_path_followed.unwrap_or(true) && want == got;
                report.fast_path_followed = Some(followed);
            }
            last_state = fw.state();
        }

        // The judge's gates: leaving the start cell, entering a goal cell.
        let cell = p.cell();
        if cell != judge.cell {
            if let (Some((_, got)), Some(c)) = (&mut plan, cell) {
                if got.is_empty() {
                    got.push(file.start);
                }
                got.push(c);
            }
            let lost = hw.mouse.lost_steps();
            if judge.cell == Some(file.start) && judge.current.is_none() {
                let kind = match fw.state() {
                    RunState::Search => Some("search"),
                    RunState::FastRun => Some("fast"),
                    _ => None,
                };
                if let (Some(kind), true) = (kind, logging) {
                    events.push((t, Event::RunStart(kind)));
                }
                judge.current = kind.map(|kind| RunReport {
                    kind,
                    start_s: t,
                    time_s: 0.0,
                    cells: 0,
                    turns: 0,
                    score_s: 0.0,
                    touched: judge.touches > 0,
                    contacts: 0,
                    lost_steps: 0,
                    peak_slip_m_s: 0.0,
                    peak_lateral_mu_g: 0.0,
                });
                judge.lost_at_start = lost;
            }
            // Back in the start cell without reaching the goal (as after a
            // touch): that run has no time.
            if cell == Some(file.start) {
                judge.current = None;
            }
            if let Some(run) = &mut judge.current {
                run.cells += 1;
                if cell.is_some_and(|c| file.goals.contains(c)) {
                    run.time_s = t - run.start_s;
                    run.lost_steps = lost - judge.lost_at_start;
                    let bonus = if run.touched { 0.0 } else { 10.0 };
                    run.score_s = run.time_s + t / 30.0 - bonus;
                    if logging {
                        events.push((t, Event::Goal(run.kind, run.time_s)));
                    }
                    judge
                        .runs
                        .push(judge.current.take().expect("matched above"));
                }
            }
            judge.cell = cell;
        }
        let q = Judge::quarter(p.heading).unwrap_or(judge.heading_q);
        let d = (q - judge.heading_q).rem_euclid(4);
        if let Some(run) = &mut judge.current {
            run.turns += d.min(4 - d) as u32;
            run.peak_slip_m_s = run.peak_slip_m_s.max(slip);
            run.peak_lateral_mu_g = run.peak_lateral_mu_g.max(lateral);
        }
        judge.heading_q = q;

        // The handler's touch: after a crash, a stall, or a stop the
        // firmware made (lost, stuck), while touches and time are left.
        if fw.state() == RunState::Done {
            let ((vx, vy), yaw_rate) = hw.mouse.world.velocity();
            let still = vx.hypot(vy) < REST_M_S && yaw_rate.abs() < REST_M_S / 0.05;
            let since = *still_for.get_or_insert(t);
            if !still {
                still_for = None;
            }
            at_rest = still && t - since >= REST_S;
        }
        let stopped = at_rest && matches!(fw.outcome(), Some(Outcome::Lost | Outcome::Stuck));
        let why = trouble.or_else(|| {
            stopped.then(|| {
                let o = fw.outcome().map_or("", crate::grid::outcome_str);
                format!("the firmware stopped ({o}) at t = {t:.2} s")
            })
        });
        if let Some(why) = why {
            let back = end + (TOUCH_S * f as f64) as u64;
            if judge.touches < scene.touches as u32 && back < limit_ticks {
                judge.touches += 1;
                if logging {
                    events.push((t, Event::Touch(judge.touches, why)));
                }
                hw.now = back;
                let t = back as f64 / f as f64;
                hw.mouse.place(start_pose, t);
                hw.due = [None; 2];
                last_ir = sample_at_rest(
                    &mut fw,
                    &mut hw,
                    &ir,
                    &mut rng,
                    t,
                    logging.then_some(&mut events),
                );
                next_ir = back + ir_ticks;
                fw.start(&mut hw);
                // A fast run to come is planned from the brain at the start.
                before_fast = Some(fw.brain().clone());
                last_state = fw.state();
                fw.poll(&mut hw);
                judge.current = None;
                judge.cell = Some(file.start);
                judge.heading_q = Judge::quarter(start_pose.heading).unwrap_or(0);
                touching_since = None;
                still_since = (t, start_pose);
                history.clear();
                believed = (fw.brain().position(), fw.brain().heading());
                plan = None;
                at_rest = false;
                still_for = None;
                continue;
            } else if !stopped {
                report.failure = Some(why);
            }
        }

        if options.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            report.failure = Some(format!("interrupted at t = {t:.2} s"));
        }
        if end >= limit_ticks {
            if judge.runs.is_empty() {
                report.failure = Some(format!(
                    "time limit: {} s passed without reaching the goal",
                    scene.time_limit_s
                ));
            }
            break;
        }
    }

    let t_end = hw.now as f64 / f as f64;
    report.maze_time_s = t_end;
    report.contacts = judge.contacts;
    report.touches = judge.touches;
    report.injected = hw.faults.injected().clone();
    report.lost_steps = hw.mouse.lost_steps();
    report.outcome = fw.outcome().map(crate::grid::outcome_str);
    report.known_walls = fw.brain().maze().clone();
    let known = fw.brain().maze();
    report.map_errors = file
        .maze
        .cells()
        .flat_map(|c| Dir::ALL.map(|d| (c, d)))
        .filter(|&(c, d)| {
            let k = known.side(c, d);
            k != Side::Unknown && k != file.maze.side(c, d)
        })
        .count() as u32;
    report.best_score_s = judge
        .runs
        .iter()
        .map(|r| r.score_s)
        .min_by(|a, b| a.total_cmp(b));
    report.runs = judge.runs;
    if report.failure.is_none() {
        report.failure = match fw.outcome() {
            Some(Outcome::Solved) if report.runs.is_empty() => {
                Some("the search ended without entering the goal".into())
            }
            Some(Outcome::Solved) => None,
            Some(Outcome::SensorFault) => Some(
                "the search ended: sensor fault (at the start key the sensors did not see walls \
                 left and right and an opening ahead, as the rules build the start cell: a \
                 receiver is stuck, or the maze's start cell breaks that rule)"
                    .into(),
            ),
            Some(o) => Some(format!("the search ended: {}", crate::grid::outcome_str(o))),
            None => Some("the search did not finish in the time limit".into()),
        };
    }
    if report.failure.is_none() && report.fast_path_followed == Some(false) {
        report.failure = Some("a fast run left the brain's planned path".into());
    }
    if report.failure.is_none() && scene.fast_runs > 0 && fw.fast_runs_done() == 0 {
        report.failure = Some("no fast run was made".into());
    }
    events.push((t_end, Event::End(report.failure.clone())));
    for r in options.recorders.iter_mut() {
        for (at, e) in &events {
            r.event(*at, e);
        }
    }
    Ok(report)
}
