//! The physics twin: the unchanged firmware on a simulated board, the
//! mouse in a rapier maze, and a judge that times the runs.
//!
//! The loop, one physics step at a time: the interrupts due in the step
//! ([`clock`]) on the twin's board ([`board`]), the world stepped, a frame
//! to the logs every 10 ms ([`logger`]), then the judge ([`judge`]), the
//! firmware's belief against the truth ([`watch`]) and the handler, who
//! touches the mouse after a crash, a stall or a stop the firmware made.
//! The scene's faults act on the board's side ([`injector`]); the report
//! is [`report`].

pub mod board;
pub mod clock;
pub mod injector;
pub mod judge;
pub mod logger;
pub mod mcu;
pub mod report;
pub mod turns;
pub mod watch;

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};

use firmware_core::{Dir, Firmware, Navigator, Outcome, RunState, Side, Tables};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

pub use report::{CellTimes, ReceiversReport, RunReport, TimeSplit, TwinReport};

use crate::log::record::{Event, Recorder, RunInfo};
use crate::mms::annotations::Annotations;
use crate::physics::ir::{IrSensors, Reading};
use crate::physics::mouse::Mouse;
use crate::physics::world::{Pose, cell_pose};
use crate::scene::Loaded;
use crate::study::bound;
use board::SimBoard;
use clock::Clock;
use injector::Injector;
use judge::Judge;
use logger::{Events, FrameIn, Logger};
use mcu::Mcu;
use turns::Turns;
use watch::Watch;

/// How long the handler's touch takes (pick up, set down, start key), s.
const TOUCH_S: f64 = 5.0;

/// Why a twin run could not start.
#[derive(Debug, thiserror::Error)]
pub enum TwinError {
    /// The maze has unknown walls or the firmware refused it.
    #[error("{0}")]
    Maze(String),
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
    /// Measure every turn of every run (see [`turns`]): the report's
    /// `turns`, and a `turn:` event in the logs.
    pub turns: bool,
    /// The search's moves from this navigator instead of the firmware's
    /// brain (`mousetwin mms --physics`); run the scene with no fast runs.
    pub navigator: Option<&'a mut dyn Navigator>,
    /// The cells as an mms mouse annotated them, written to the logs
    /// whenever they change.
    pub annotations: Option<&'a RefCell<Annotations>>,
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
    let cfg = crate::firmware_config(loaded);
    let tables = Tables::new(&cfg);
    let fw = Firmware::new(
        cfg,
        &tables,
        &file.search_config(loaded.strategy, scene.search_runs),
    )
    .map_err(|e| {
        TwinError::Maze(format!(
            "{}: the firmware cannot use this maze: {e:?}",
            file.name
        ))
    })?;
    let pose = start_pose(loaded);
    let mut mouse = Mouse::new(Some(file), robot, pose, 1.0 / scene.physics_hz);
    let logging = !options.recorders.is_empty();
    if logging {
        begin_logs(loaded, &mut options.recorders);
    }
    let report = TwinReport::new(
        file.name.clone(),
        robot.name.clone(),
        loaded.strategy.name(),
        scene.seed,
        fw.brain().maze().clone(),
    );
    let mut twin = Twin {
        loaded,
        watch: Watch::new(options.trace, &fw),
        fw,
        board: SimBoard::new(
            &mut mouse,
            Injector::new(&scene.faults, robot, scene.seed),
            robot.timer_hz as u64,
        ),
        ir: IrSensors::new(&robot.ir, scene.faults.ir_noise_mm),
        rng: ChaCha8Rng::seed_from_u64(scene.seed),
        clock: Clock::new(
            robot.timer_hz as u64,
            scene.physics_hz,
            (robot.ir.period_us as u64, robot.ir.latency_us as u64),
            scene.time_limit_s,
        ),
        // Accelerations as 10 ms means.
        judge: Judge::new(
            file.start,
            file.goals,
            pose,
            (scene.physics_hz / 100.0).round() as usize,
        ),
        mcu: Mcu::new(&robot.mcu, robot.timer_hz as u64),
        turns: options.turns.then(Turns::default),
        logger: Logger::default(),
        events: Events::new(logging),
        report,
        last_ir: [Reading::default(); 5],
        ir_burst: None,
        start_pose: pose,
        mu_g: robot.tyre_mu * crate::robot::G,
        step_index: 0,
        notes_logged: 0,
        guard_logged: false,
    };
    twin.power_up();
    while !twin.judge.at_rest() && twin.report.failure.is_none() {
        if !twin.step(&mut options) {
            break;
        }
    }
    Ok(twin.finish(&mut options.recorders))
}

/// Where the handler sets the mouse down: the start cell's centre, facing
/// out, with the scene's placement error.
fn start_pose(loaded: &Loaded) -> Pose {
    let file = &loaded.maze;
    let mut pose = cell_pose(file.start, file.start_heading());
    let (along, across, turn) = loaded.scene.start_error;
    (pose.x, pose.y) = pose.apply((along / 1000.0, across / 1000.0));
    pose.heading += turn.to_radians();
    pose
}

/// Begins every log with what is fixed for the whole run.
fn begin_logs(loaded: &Loaded, recorders: &mut [&mut dyn Recorder]) {
    let robot = &loaded.robot;
    let info = RunInfo::new(
        loaded.path.display().to_string(),
        robot.name.clone(),
        loaded.scene.seed,
        &loaded.maze,
        robot,
    );
    for r in recorders.iter_mut() {
        r.begin(&info);
    }
}

/// The competition under way.
struct Twin<'a, 't> {
    loaded: &'a Loaded,
    fw: Firmware<'t>,
    board: SimBoard<'a>,
    ir: IrSensors,
    /// The sensor noise's random stream (the faults have their own).
    rng: ChaCha8Rng,
    clock: Clock,
    /// The main loop's time.
    mcu: Mcu,
    judge: Judge,
    /// The turn measurements, when asked for.
    turns: Option<Turns>,
    watch: Watch,
    logger: Logger,
    events: Events,
    report: TwinReport,
    /// The readings of the last IR period (with the firmware's codes),
    /// for the logs.
    last_ir: [Reading; 5],
    /// A burst whose outputs the IR interrupt reads at the tick given.
    ir_burst: Option<(u64, [Reading; 5])>,
    /// Where the mouse starts, and where the handler sets it down.
    start_pose: Pose,
    /// μ·g, m/s².
    mu_g: f64,
    /// Physics steps made.
    step_index: u64,
    /// The version of the mouse's annotations last logged.
    notes_logged: u64,
    /// The firmware's dropout guard was logged.
    guard_logged: bool,
}

impl Twin<'_, '_> {
    /// Power-up and the start key: the firmware takes its vote at rest
    /// from the IR periods that follow, then sets off.
    fn power_up(&mut self) {
        self.fw.start(&mut self.board);
        self.mcu.ran(&self.fw, self.board.now);
        self.watch.started(&self.fw);
        self.report.trajectory.push(self.start_pose);
    }

    /// One physics step: the interrupts due in it, the world stepped, the
    /// logs, the judge's checks and the handler. False once the time is up.
    fn step(&mut self, options: &mut Options) -> bool {
        let scene = &self.loaded.scene;
        let end = self.clock.step_end(self.board.now);
        let nav: Option<&mut dyn Navigator> = match options.navigator {
            Some(ref mut n) => Some(&mut **n),
            None => None,
        };
        self.interrupts_until(end, nav);
        self.board.now = end;
        self.board
            .mouse
            .advance_rotors(end as f64 / self.clock.hz as f64);
        self.board
            .mouse
            .set_grip(self.board.faults.grip(end as f64 / self.clock.hz as f64));
        let sample = self.board.mouse.step();
        self.step_index += 1;
        let t = self.clock.secs(end);
        let p = self.board.mouse.pose();
        let lateral = self.judge.lateral(sample.lateral, self.mu_g);
        // Only the logs plot the forward mean: no work for it otherwise.
        let forward = if self.events.on() {
            self.judge.forward(sample.forward, self.mu_g)
        } else {
            0.0
        };
        let frame_due = self
            .step_index
            .is_multiple_of((scene.physics_hz as u64 / 100).max(1));
        if frame_due {
            self.report.trajectory.push(p);
        }
        if frame_due && self.events.on() {
            let input = FrameIn {
                t_s: t,
                pose: p,
                sample: &sample,
                lateral_mu_g: lateral,
                forward_mu_g: forward,
                mu_g: self.mu_g,
                ir: self.last_ir,
            };
            let (fw, board) = (&self.fw, &self.board);
            self.logger
                .frame(input, fw, board, &mut options.recorders, &mut self.events);
            if let Some(notes) = options.annotations {
                let notes = notes.borrow();
                if notes.version != self.notes_logged {
                    self.notes_logged = notes.version;
                    for r in options.recorders.iter_mut() {
                        r.annotations(t, &notes);
                    }
                }
            }
        }
        let slip = sample.slip[0].max(sample.slip[1]);
        if let Some(turns) = &mut self.turns {
            turns.step(self.board.mouse.world.clearance(), lateral, slip);
        }
        self.report.peak_slip_m_s = self.report.peak_slip_m_s.max(slip);
        self.report.peak_lateral_mu_g = self.report.peak_lateral_mu_g.max(lateral);
        if !self.judge_step(t, p, slip, lateral) {
            return true;
        }
        if options.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            self.report.failure = Some(format!("interrupted at t = {t:.2} s"));
        }
        if end >= self.clock.limit_ticks {
            if self.judge.runs.is_empty() {
                self.report.failure = Some(format!(
                    "time limit: {} s passed without reaching the goal",
                    scene.time_limit_s
                ));
            }
            return false;
        }
        true
    }

    /// The judge's and the handler's part of a step at `t`, the mouse at
    /// `p`. False when the handler touched the mouse (the step ends there).
    fn judge_step(&mut self, t: f64, p: Pose, slip: f64, lateral: f64) -> bool {
        let state = self.fw.state();
        // What makes the handler touch the mouse, or else ends the
        // competition: a crash or a stall.
        let touching = self.board.mouse.world.touching();
        let mut trouble = self.judge.contacts(touching, t, p, state, &mut self.events);
        if let Some(stall) = self.judge.stall(t, p, state) {
            trouble = Some(stall);
        }
        let file = &self.loaded.maze;
        self.watch
            .decisions(&self.fw, p, t, file, &mut self.report, &mut self.events);
        self.watch.state_changes(&self.fw, &mut self.report);
        if !self.guard_logged && self.fw.receivers().guarded {
            self.guard_logged = true;
            let rx = ReceiversReport::from(self.fw.receivers());
            self.events
                .push(t, Event::Guarded(rx.missed_share().unwrap_or(0.0)));
        }
        let cell = p.cell();
        if self.judge.changed_cell(cell) {
            self.watch.cell_entered(cell, file.start, t);
            let lost = self.board.mouse.lost_steps();
            let from = self.judge.cell();
            self.judge
                .gates(cell, t, self.fw.state(), lost, &mut self.events);
            if let Some(turns) = &mut self.turns {
                let before = turns.done.len();
                turns.crossed(from, cell, p, t, self.judge.current_run());
                for turn in &turns.done[before..] {
                    self.events.push(t, Event::Turn(turns::line(turn)));
                }
            }
        }
        self.judge.turns(p.heading, slip, lateral);
        if self.fw.state() == RunState::Done {
            self.judge.watch_rest(t, self.board.mouse.world.velocity());
        }
        let stopped = self.judge.at_rest()
            && matches!(self.fw.outcome(), Some(Outcome::Lost | Outcome::Stuck));
        let why = trouble.or_else(|| {
            stopped.then(|| {
                let o = self.fw.outcome().map_or("", Outcome::name);
                format!("the firmware stopped ({o}) at t = {t:.2} s")
            })
        });
        if let Some(why) = why {
            match self.touch(t, why) {
                Ok(()) => return false,
                Err(why) if !stopped => self.report.failure = Some(why),
                Err(_) => {}
            }
        }
        true
    }

    /// The handler's touch, for `why`, while touches and time are left:
    /// the mouse back at the start [`TOUCH_S`] later and the start key
    /// (the firmware then takes its vote at rest). Gives `why` back when
    /// no touch is left.
    fn touch(&mut self, t: f64, why: String) -> Result<(), String> {
        let end = self.board.now;
        let back = end + (TOUCH_S * self.clock.hz as f64) as u64;
        if self.judge.touches >= self.loaded.scene.touches as u32 || back >= self.clock.limit_ticks
        {
            return Err(why);
        }
        self.judge.touches += 1;
        self.events.push(t, Event::Touch(self.judge.touches, why));
        self.board.now = back;
        let t = back as f64 / self.clock.hz as f64;
        self.board.mouse.place(self.start_pose, t);
        self.board.due = [None; 2];
        self.ir_burst = None;
        self.clock.next_ir = back + self.clock.ir_ticks;
        self.mcu.touched();
        self.fw.start(&mut self.board);
        self.watch.touch_begun(&self.fw);
        self.mcu.ran(&self.fw, back);
        self.judge.touched(t, self.start_pose);
        self.watch.touch_ended(&self.fw);
        if let Some(turns) = &mut self.turns {
            turns.touched();
        }
        Ok(())
    }

    /// The report of the competition, its end sent to the logs.
    fn finish(mut self, recorders: &mut [&mut dyn Recorder]) -> TwinReport {
        let file = &self.loaded.maze;
        let t_end = self.board.now as f64 / self.clock.hz as f64;
        let r = &mut self.report;
        r.maze_time_s = t_end;
        r.contacts = self.judge.contacts;
        r.touches = self.judge.touches;
        r.injected = self.board.faults.injected().clone();
        r.lost_steps = self.board.mouse.lost_steps();
        r.outcome = self.fw.outcome().map(Outcome::name);
        r.mcu = self.mcu.report;
        r.receivers = self.fw.receivers().into();
        r.known_walls = self.fw.brain().maze().clone();
        let known = self.fw.brain().maze();
        r.map_errors = file
            .maze
            .cells()
            .flat_map(|c| Dir::ALL.map(|d| (c, d)))
            .filter(|&(c, d)| {
                let k = known.side(c, d);
                k != Side::Unknown && k != file.maze.side(c, d)
            })
            .count() as u32;
        r.runs = std::mem::take(&mut self.judge.runs);
        // Each timed fast run entered the goal; so did the paths driven
        // that end in it, in the same order.
        let mut paths = self
            .watch
            .driven
            .iter()
            .filter(|p| p.cells.last().is_some_and(|&c| file.goals.contains(c)));
        let (robot, profile) = (&self.loaded.robot, self.loaded.firmware());
        for run in r.runs.iter_mut().filter(|run| run.kind == "fast") {
            let Some(p) = paths.next() else { continue };
            let bound = |share| {
                let cell = crate::physics::world::CELL_M;
                bound::bound(robot, profile, &p.cells, cell, share)
            };
            let (full, margin) = (bound(1.0), bound(robot.grip_margin));
            run.bound_s = full.as_ref().map(|b| b.time_s);
            run.margin_bound_s = margin.as_ref().map(|b| b.time_s);
            if let (Some(full), Some(margin), Some(pieces)) =
                (full, margin, bound::pieces(&p.cells))
            {
                // The time in each cell between the start and the goal.
                let run_s: Vec<f64> = p.entered_s.windows(2).map(|w| w[1] - w[0]).collect();
                run.split = Some(TimeSplit::new(
                    &pieces,
                    &run_s,
                    &margin.cell_s,
                    &full.cell_s,
                ));
            }
        }
        r.turns = self.turns.take().map(|t| t.done).unwrap_or_default();
        r.best_score_s = r
            .runs
            .iter()
            .map(|r| r.score_s)
            .min_by(|a, b| a.total_cmp(b));
        let fast_runs = self.loaded.scene.fast_runs;
        r.conclude(self.fw.outcome(), fast_runs, self.fw.fast_runs_done());
        self.events.push(t_end, Event::End(r.failure.clone()));
        self.events.flush(recorders);
        self.report
    }
}
