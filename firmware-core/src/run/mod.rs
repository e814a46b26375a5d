//! The run state machine: search run, fast runs and the way home, driven by
//! the board's interrupts.
//!
//! A board calls four entry points: [`Firmware::start`] (the start key),
//! [`Firmware::on_timer`] (a motor's timer compare match),
//! [`Firmware::on_sensors`] (an IR sample of the five receivers) and
//! [`Firmware::poll`] (the main loop). It implements [`Board`]: step pulses,
//! the motor timers and a millisecond clock.
//!
//! Motion is planned between cell edges: the mouse is "in" a cell from the
//! moment it crosses the cell's entry edge, where it reads the cell's walls
//! and the brain decides. A straight is a whole number of cells; a 90° turn
//! is a continuous quarter circle of half a cell's radius inside the cell
//! (outer wheel at speed, inner wheel at K = R1/R2 of it, §4.3); a 180° turn
//! drives to the cell's centre, stops (aligned on the front wall), pivots
//! and drives back out. Runs begin and end at rest at a cell centre.

use crate::accel::AccelTable;
use crate::maze::Rel;
use crate::motor::{Drive, Leg, Motor, Profile};
use crate::path::MotionLimits;
use crate::search::{Brain, Decision, Move, Outcome, Phase, RouteKind, SearchConfig, Walls};

/// Sensor order in a sample, thesis §1: left (U1), front-left (U2), front
/// (U3), front-right (U4), right (U5).
pub const SENSORS: usize = 5;

/// Receiver codes of a side sensor (U1, U5), thesis table 4.2: no wall.
pub const SIDE_NONE: u8 = 0x00;
/// Side sensor: a wall, farther than the centred distance.
pub const SIDE_FAR: u8 = 0x01;
/// Side sensor: a wall at the centred distance or nearer.
pub const SIDE_NEAR: u8 = 0x03;
/// Diagonal sensor (U2, U4) bit: too close to that side's wall.
pub const DIAG_CLOSE: u8 = 0x01;
/// Front sensor (U3) bit: a wall ahead, within the next cell.
pub const FRONT_WALL: u8 = 0x01;
/// Front sensor bit (the twin's addition to table 4.2): the wall ahead is
/// as near as it is just before the edge of the cell it closes.
pub const FRONT_EDGE: u8 = 0x02;
/// Front sensor bit (the twin's addition to table 4.2): the wall is at the
/// alignment distance.
pub const FRONT_NEAR: u8 = 0x04;

/// Steps before a cell edge at which the walls are read and the brain
/// decides, so that the next move is queued before the edge.
const LOOKAHEAD: u32 = 8;

/// IR samples in a row that must agree before the firmware acts on them:
/// the same posture correction, a post's face, the front wall's distance.
/// A receiver that drops out (or sees a glint) for fewer samples is
/// ignored.
const DEBOUNCE: u8 = 3;

/// IR samples (at most 16) whose majority gives the walls at a decision.
const VOTE: u8 = 16;

/// The robot-specific constants the firmware is built with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Config {
    /// Timer clock, Hz (50 MHz on the LM3S615).
    pub timer_hz: u32,
    /// Wheel travel per step, nm.
    pub step_nm: u32,
    /// Track: distance between the wheels' contact lines, µm.
    pub track_um: u32,
    /// Cell pitch, mm.
    pub cell_mm: u32,
    /// Search-run acceleration, steps/s² (the thesis' β = 1000).
    pub search_accel: u32,
    /// Search speed on straights and (outer wheel) in turns, steps/s.
    pub search_speed: u32,
    /// Fast-run acceleration, steps/s².
    pub fast_accel: u32,
    /// Fast-run top speed, steps/s.
    pub fast_top_speed: u32,
    /// Fast-run speed of the outer wheel in turns, steps/s.
    pub fast_turn_speed: u32,
    /// Straight before and after a continuous turn's arc, µm: the arc's
    /// radius is half a cell less this.
    pub turn_straight_um: u32,
    /// Turn calibration: the arc's radius is made this much smaller, µm,
    /// so that it does not end outside its line (the tyres' lateral give
    /// and the yaw lag carry the mouse out; thesis §4.3: "the real K
    /// differs from R1/R2").
    pub turn_inset_um: u32,
    /// Turn calibration: how far the mouse ends behind the arc's end, µm;
    /// the straight after the arc is that much longer.
    pub turn_lag_um: u32,
    /// Continuous 90° turns in the search (else stop and pivot, §4.3).
    pub search_continuous_turns: bool,
    /// Continuous 90° turns in fast runs.
    pub fast_continuous_turns: bool,
    /// Peak wheel speed of a pivot, steps/s (search table).
    pub pivot_speed: u32,
    /// Travel left to the stop point when the front sensor first reports
    /// [`FRONT_NEAR`], µm.
    pub align_um: u32,
    /// Axle to the next cell edge when the front sensor first reports
    /// [`FRONT_EDGE`], µm.
    pub edge_at_front_um: u32,
    /// Axle to the next cell edge when a side sensor (U1, U5) stops seeing
    /// a wall (the far face of a post), µm.
    pub edge_at_wall_end_um: u32,
    /// Axle to the next cell edge when a side sensor starts seeing a wall
    /// (the near face of a post), µm.
    pub edge_at_wall_start_um: u32,
    /// Fewest left-motor steps between two posture corrections.
    pub posture_gap: u16,
    /// Time kept in hand to start a fast run (the run, the way home and a
    /// margin), ms: no fast run starts later than `time_limit_ms` less it.
    pub reserve_ms: u32,
    /// Most start-to-goal trips of the search (at least 1).
    pub search_trips: u8,
    /// Fast runs after the search run.
    pub fast_runs: u8,
    /// Competition time limit, ms.
    pub time_limit_ms: u32,
}

/// The two acceleration tables; constant data (flash on the board).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tables {
    /// Search table (search acceleration).
    pub search: AccelTable,
    /// Fast-run table (fast-run acceleration).
    pub fast: AccelTable,
}

impl Tables {
    /// The tables a configuration uses.
    pub const fn new(cfg: &Config) -> Tables {
        Tables {
            search: AccelTable::new(cfg.timer_hz, cfg.search_accel),
            fast: AccelTable::new(cfg.timer_hz, cfg.fast_accel),
        }
    }
}

/// What the board does for the firmware.
pub trait Board {
    /// Issues one step pulse to `motor`.
    fn pulse(&mut self, motor: Motor, forward: bool);
    /// Arms `motor`'s timer to match `counts` ticks after now, or stops it.
    fn arm(&mut self, motor: Motor, counts: Option<u32>);
    /// Milliseconds since power-up.
    fn millis(&self) -> u32;
}

/// Where the mouse is in its run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunState {
    /// Waiting for the start key.
    Idle,
    /// The search run (to the goal and back).
    Search,
    /// Stopping in the start cell and turning to face out.
    Homing,
    /// A fast run to the goal.
    FastRun,
    /// Driving home between fast runs.
    Returning,
    /// Finished; the mouse is at rest.
    Done,
}

/// How a move's last straight ends.
#[derive(Clone, Copy, PartialEq, Eq)]
enum End {
    /// At cruise speed (search, way home).
    Cruise,
    /// At turn speed: a turn follows (fast run).
    Turn,
    /// At rest at the centre of the move's last cell.
    Stop,
}

/// Where the queued motion ends.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Place {
    /// Crossing a cell's entry edge, at speed.
    Edge,
    /// At rest at a cell centre.
    Centre,
}

#[derive(Clone, Copy)]
struct Segment {
    legs: [Leg; 2],
    /// Read the walls and decide near its end.
    decide: bool,
    /// Straight, both wheels forward: posture correction applies.
    straight: bool,
    /// Stop on the front wall.
    align: bool,
}

const QUEUE: usize = 6;

/// A sensor change that fixes the mouse's position once it has held for
/// [`DEBOUNCE`] samples.
#[derive(Clone, Copy)]
struct Pending {
    /// The sensor that changed.
    sensor: usize,
    /// Axle to the next cell edge (or, for [`FRONT_NEAR`], travel left to
    /// the stop point) when it changed, µm.
    distance_um: u32,
    /// The odometer when it changed.
    odometer: u32,
    /// What the sensor reports since it changed: a wall seen (side
    /// sensors), [`FRONT_EDGE`] or [`FRONT_NEAR`] (front).
    state: bool,
    /// Samples it has held.
    held: u8,
    /// Front wall alignment on a stopping straight (else a cell edge).
    stop: bool,
}

#[derive(Clone, Copy)]
struct Indexes {
    search: u16,
    pivot: u16,
    fast_top: u16,
    fast_turn: u16,
    fast_pivot: u16,
}

/// Why the firmware cannot run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FirmwareError {
    /// The maze brain refused the configuration.
    Search(crate::search::ConfigError),
    /// A step length, track or speed of zero, or a track wider than a cell.
    Geometry,
}

/// The firmware.
pub struct Firmware<'t> {
    cfg: Config,
    tables: &'t Tables,
    brain: Brain,
    limits: MotionLimits,
    idx: Indexes,
    state: RunState,
    outcome: Option<Outcome>,
    drives: [Drive; 2],
    current: [Option<Segment>; 2],
    queue: [Option<Segment>; QUEUE],
    queue_start: usize,
    queue_len: usize,
    taken: [usize; 2],
    fast_table: bool,
    place: Place,
    levels: [u8; SENSORS],
    previous: [u8; SENSORS],
    /// Per wall sensor (left, front, right), one bit per sample (newest
    /// lowest): a wall seen.
    seen: [u16; 3],
    samples: u8,
    /// Left-motor steps issued since power-up (the odometer that times a
    /// sensor change that is still being confirmed).
    odometer: u32,
    /// A post's face or the front wall's distance seen, not yet confirmed.
    pending: Option<Pending>,
    /// Samples the alignment state of the left, front and right sensors
    /// has held.
    held: [u8; 3],
    decide_now: bool,
    next_move: Option<Move>,
    since_skip: u16,
    half_steps_owed: u8,
    request: (i8, u8),
    aligned: bool,
    residual_nm: i64,
    facing_out: bool,
    fast_runs_done: u8,
    trips: u8,
}

/// Inner and outer wheel radii of a continuous 90° turn, µm.
fn turn_radii(cfg: &Config) -> (u64, u64) {
    let radius = (cfg.cell_mm as u64 * 500).saturating_sub(cfg.turn_straight_um as u64);
    let half_track = cfg.track_um as u64 / 2;
    (radius.saturating_sub(half_track), radius + half_track)
}

/// A quarter of the circumference of radius `r_um`, µm (π ≈ 355/113).
fn quarter_circle(r_um: u64) -> u64 {
    355 * r_um / 226
}

impl<'t> Firmware<'t> {
    /// Boots the firmware for a maze: the brain knows the outer walls only.
    pub fn new(
        cfg: Config,
        tables: &'t Tables,
        search: &SearchConfig,
    ) -> Result<Firmware<'t>, FirmwareError> {
        if cfg.step_nm == 0
            || cfg.track_um == 0
            || cfg.track_um >= cfg.cell_mm * 1000
            || cfg.search_speed == 0
            || cfg.fast_top_speed == 0
            || cfg.fast_turn_speed == 0
            || cfg.pivot_speed == 0
        {
            return Err(FirmwareError::Geometry);
        }
        let brain = Brain::new(search).map_err(FirmwareError::Search)?;
        let mm_s = |steps: u32| (steps as u64 * cfg.step_nm as u64 / 1_000_000) as u32;
        let f = cfg.timer_hz;
        let idx = Indexes {
            search: tables.search.index_for(f, cfg.search_speed),
            pivot: tables.search.index_for(f, cfg.pivot_speed),
            fast_top: tables.fast.index_for(f, cfg.fast_top_speed),
            fast_turn: tables.fast.index_for(f, cfg.fast_turn_speed),
            fast_pivot: tables.fast.index_for(f, cfg.pivot_speed),
        };
        // The time plan sees a turn's centre speed: (1 + K)/2 of the outer's.
        let (r1, r2) = turn_radii(&cfg);
        let turn_centre = (cfg.fast_turn_speed as u64 * (r1 + r2) / (2 * r2)) as u32;
        Ok(Firmware {
            limits: MotionLimits {
                cell_mm: cfg.cell_mm,
                accel_mm_s2: mm_s(cfg.fast_accel).max(1),
                top_speed_mm_s: mm_s(cfg.fast_top_speed).max(1),
                turn_speed_mm_s: mm_s(turn_centre).max(1),
            },
            cfg,
            tables,
            brain,
            idx,
            state: RunState::Idle,
            outcome: None,
            drives: [Drive::default(); 2],
            current: [None; 2],
            queue: [None; QUEUE],
            queue_start: 0,
            queue_len: 0,
            taken: [0; 2],
            fast_table: false,
            place: Place::Centre,
            levels: [0; SENSORS],
            previous: [0; SENSORS],
            seen: [0; 3],
            samples: 0,
            odometer: 0,
            pending: None,
            held: [0; 3],
            decide_now: false,
            next_move: None,
            since_skip: u16::MAX,
            half_steps_owed: 0,
            request: (0, 0),
            aligned: false,
            residual_nm: 0,
            facing_out: false,
            fast_runs_done: 0,
            trips: 0,
        })
    }

    /// The maze brain (for a debugger or display; the firmware owns it).
    pub fn brain(&self) -> &Brain {
        &self.brain
    }

    /// The run state.
    pub fn state(&self) -> RunState {
        self.state
    }

    /// How the search ended, once it has.
    pub fn outcome(&self) -> Option<Outcome> {
        self.outcome
    }

    /// Fast runs completed.
    pub fn fast_runs_done(&self) -> u8 {
        self.fast_runs_done
    }

    /// The motion limits the fast-run plan assumes.
    pub fn limits(&self) -> &MotionLimits {
        &self.limits
    }

    /// The start key: the mouse stands at rest at the start cell's centre,
    /// facing its open side. Reads the start cell's walls and sets off.
    ///
    /// Pressed again after the start, it is a touch (thesis §5): the
    /// handler has put the mouse back there, and the firmware goes on with
    /// its map: the search where it stopped, else the fast runs still to
    /// make. The rules build the start cell with walls left and right and
    /// open ahead; when the sensors do not see it so, a receiver is faulty
    /// and the mouse stays put ([`Outcome::SensorFault`]).
    pub fn start<B: Board>(&mut self, hw: &mut B) {
        let walls = self.read_walls();
        if !walls.left || !walls.right || walls.front {
            self.halt(hw);
            self.outcome = Some(Outcome::SensorFault);
            self.state = RunState::Done;
            return;
        }
        match (self.state, self.outcome) {
            (RunState::Idle, _) => {}
            (_, Some(Outcome::NoPath)) => return,
            _ => {
                self.halt(hw);
                self.brain.restart();
                if self.outcome == Some(Outcome::Solved) && self.brain.phase() == Phase::Done {
                    // Back at the start, facing out: the next fast run.
                    self.state = RunState::Homing;
                    self.facing_out = true;
                    return;
                }
                // The search goes on (the restart may have reopened it).
                self.outcome = None;
            }
        }
        self.state = RunState::Search;
        self.decide(hw);
    }

    /// Stops both motors and forgets the motion queued.
    fn halt<B: Board>(&mut self, hw: &mut B) {
        for motor in [Motor::Left, Motor::Right] {
            self.drives[motor as usize].halt();
            hw.arm(motor, None);
        }
        self.current = [None; 2];
        self.queue_len = 0;
        self.taken = [0; 2];
        self.decide_now = false;
        self.next_move = None;
        self.pending = None;
        self.place = Place::Centre;
        self.residual_nm = 0;
        self.fast_table = false;
    }

    /// The IR sample interrupt: the five receivers' codes (table 4.2).
    pub fn on_sensors(&mut self, levels: [u8; SENSORS]) {
        self.previous = core::mem::replace(&mut self.levels, levels);
        let walls = [
            levels[0] != SIDE_NONE,
            levels[2] & FRONT_WALL != 0,
            levels[4] != SIDE_NONE,
        ];
        for (seen, wall) in self.seen.iter_mut().zip(walls) {
            *seen = *seen << 1 | wall as u16;
        }
        self.samples = self.samples.saturating_add(1).min(VOTE);
        self.align_on_front_wall();
        self.align_on_wall_edges();
        self.confirm_pending();
        self.correct_posture();
    }

    /// A motor's timer compare match: issue its step, program the next.
    pub fn on_timer<B: Board>(&mut self, motor: Motor, hw: &mut B) {
        let m = motor as usize;
        let (tick, next) = self.drives[m].tick(self.table());
        if let Some(forward) = tick.pulse {
            hw.pulse(motor, forward);
            if motor == Motor::Left {
                self.odometer = self.odometer.wrapping_add(1);
            }
        }
        if motor == Motor::Left {
            self.since_skip = self.since_skip.saturating_add(1);
        }
        let remaining = self.drives[m].remaining();
        if let Some(seg) = &mut self.current[m] {
            // The wheel with the longer leg times the decision.
            let reference = if seg.legs[0].steps >= seg.legs[1].steps {
                0
            } else {
                1
            };
            if seg.decide && m == reference && remaining <= LOOKAHEAD {
                seg.decide = false;
                self.decide_now = true;
            }
        }
        if tick.leg_done {
            self.current[m] = None;
            self.begin_next(motor, hw);
        } else {
            hw.arm(motor, next);
        }
    }

    /// One pass of the main loop: decisions and run transitions.
    pub fn poll<B: Board>(&mut self, hw: &mut B) {
        if core::mem::take(&mut self.decide_now) {
            self.decide(hw);
        }
        let idle = self.current.iter().all(Option::is_none) && self.queue_len == 0;
        if !idle {
            return;
        }
        match self.state {
            RunState::Homing => self.next_fast_run(hw),
            RunState::Returning => {
                // At rest in the start cell, facing in: turn to face out.
                self.state = RunState::Homing;
                self.queue_pivot(Rel::Back);
                self.brain.turn_in_place(Rel::Back);
                self.facing_out = true;
                self.kick(hw);
            }
            RunState::FastRun => {
                self.fast_runs_done += 1;
                if self.fast_runs_done < self.cfg.fast_runs && self.time_for_a_run(hw) {
                    self.go_home(hw);
                } else {
                    self.state = RunState::Done;
                }
            }
            _ => {}
        }
    }

    fn table(&self) -> &'t AccelTable {
        if self.fast_table {
            &self.tables.fast
        } else {
            &self.tables.search
        }
    }

    /// The walls by the majority of the last [`VOTE`] samples (a tie is a
    /// wall): a receiver that drops out or sees a glint for a moment does
    /// not change the map.
    fn read_walls(&self) -> Walls {
        let n = self.samples.max(1) as u32;
        let window = if n >= VOTE as u32 {
            u16::MAX
        } else {
            (1u16 << n) - 1
        };
        let wall = |i: usize| 2 * (self.seen[i] & window).count_ones() >= n;
        Walls {
            left: wall(0),
            front: wall(1),
            right: wall(2),
        }
    }

    fn time_for_a_run<B: Board>(&self, hw: &B) -> bool {
        hw.millis().saturating_add(self.cfg.reserve_ms) <= self.cfg.time_limit_ms
    }

    /// A decision point: the mouse is about to enter a cell, whose walls
    /// the sensors see now.
    fn decide<B: Board>(&mut self, hw: &mut B) {
        match self.state {
            RunState::Search => {
                self.brain.sense(self.read_walls());
                // A new trip out begins at the start: not past the limit.
                let at_start = self.brain.position() == self.brain.start();
                if at_start
                    && self.brain.phase() == Phase::ToGoal
                    && self.trips >= self.cfg.search_trips
                {
                    self.brain.end_search();
                }
                let before = self.brain.phase();
                let decision = self.brain.decide();
                if before == Phase::ToGoal && self.brain.phase() != Phase::ToGoal {
                    self.trips = self.trips.saturating_add(1);
                }
                match decision {
                    Decision::Go(mv) => self.queue_move(mv, End::Cruise),
                    Decision::Finished(outcome @ (Outcome::Lost | Outcome::Stuck)) => {
                        // The map contradicts itself or the sensors: where
                        // the mouse is is not known, so no half cell on to a
                        // centre, but the shortest stop.
                        self.outcome = Some(outcome);
                        self.state = RunState::Homing;
                        self.queue_brake();
                    }
                    Decision::Finished(outcome) => {
                        self.outcome = Some(outcome);
                        self.state = RunState::Homing;
                        if self.place == Place::Edge {
                            self.queue_stop();
                        }
                        if self.brain.position() == self.brain.start() {
                            // Face out again (entering, the mouse faces in;
                            // set down by the handler, it already faces out).
                            let turn = self.brain.heading().rel_to(self.brain.start_heading());
                            if turn != Rel::Front {
                                self.queue_pivot(turn);
                                self.brain.turn_in_place(turn);
                            }
                            self.facing_out = true;
                        }
                    }
                }
            }
            RunState::FastRun | RunState::Returning => {
                if let Some(mv) = self.next_move.take() {
                    self.next_move = self.follow_plan();
                    let end = self.end_after(self.next_move);
                    self.queue_move(mv, end);
                }
            }
            _ => {}
        }
        self.kick(hw);
    }

    /// The next move of the fast run or the way home.
    fn follow_plan(&mut self) -> Option<Move> {
        if self.state == RunState::FastRun {
            let limits = self.limits;
            self.brain.next_fast_move(RouteKind::LeastTime, &limits)
        } else {
            self.brain.next_home_move()
        }
    }

    fn end_after(&self, next: Option<Move>) -> End {
        match (next, self.state) {
            (None, _) => End::Stop,
            (Some(_), RunState::FastRun) => End::Turn,
            _ => End::Cruise,
        }
    }

    /// At rest at the start, facing out: a fast run if the search solved
    /// the maze and time allows.
    fn next_fast_run<B: Board>(&mut self, hw: &mut B) {
        let ready = self.outcome == Some(Outcome::Solved) && self.facing_out;
        if !ready || self.fast_runs_done >= self.cfg.fast_runs || !self.time_for_a_run(hw) {
            self.state = RunState::Done;
            return;
        }
        self.state = RunState::FastRun;
        self.fast_table = true;
        let limits = self.limits;
        if self
            .brain
            .plan_fast_run(RouteKind::LeastTime, &limits)
            .is_none()
        {
            self.state = RunState::Done;
            return;
        }
        self.start_plan(hw);
    }

    /// At rest at the goal: plan the way home.
    fn go_home<B: Board>(&mut self, hw: &mut B) {
        self.state = RunState::Returning;
        self.fast_table = false;
        self.facing_out = false;
        if self.brain.plan_home().is_none() {
            self.state = RunState::Done;
            return;
        }
        self.start_plan(hw);
    }

    fn start_plan<B: Board>(&mut self, hw: &mut B) {
        match self.follow_plan() {
            Some(first) => {
                self.next_move = self.follow_plan();
                let end = self.end_after(self.next_move);
                self.queue_move(first, end);
                self.kick(hw);
            }
            None => self.state = RunState::Done,
        }
    }

    fn cruise(&self) -> (u16, u16) {
        if self.fast_table {
            (self.idx.fast_top, self.idx.fast_turn)
        } else {
            (self.idx.search, self.idx.search)
        }
    }

    /// Whether 90° turns of the current run are continuous (else in place).
    fn continuous_turns(&self) -> bool {
        if self.fast_table {
            self.cfg.fast_continuous_turns
        } else {
            self.cfg.search_continuous_turns
        }
    }

    /// Steps for `um` of straight, carrying the rounding to the next one.
    fn straight_steps(&mut self, um: u64) -> u32 {
        let exact = um as i64 * 1000 + self.residual_nm;
        let step = self.cfg.step_nm as i64;
        let steps = ((exact + step / 2) / step).max(0);
        self.residual_nm = exact - steps * step;
        steps as u32
    }

    fn steps(&self, um: u64) -> u32 {
        ((um * 1000 + self.cfg.step_nm as u64 / 2) / self.cfg.step_nm as u64) as u32
    }

    /// Queues the segments of one move from the current place.
    fn queue_move(&mut self, mv: Move, end: End) {
        let cell = self.cfg.cell_mm as u64 * 1000;
        let cells = mv.cells.max(1) as u64;
        let mut straight_um = match (mv.turn, self.place) {
            (Rel::Front, Place::Edge) => cells * cell,
            (Rel::Left | Rel::Right, Place::Edge) if self.continuous_turns() => {
                // A short straight, the arc, and the same straight out: on
                // the straights the walls can fix the position.
                let (_, speed) = self.cruise();
                let lead = self.cfg.turn_straight_um as u64;
                if lead > 0 {
                    self.queue_straight(lead, speed, speed, false, false);
                }
                self.queue_arc(mv.turn);
                // The arc is drawn in by the inset; the straight after it
                // makes up the inset and the calibrated lag.
                (cells - 1) * cell
                    + lead
                    + self.cfg.turn_inset_um as u64
                    + self.cfg.turn_lag_um as u64
            }
            (turn, Place::Edge) => {
                // In place: to the centre (aligned on a front wall), pivot,
                // and out again.
                self.queue_stop();
                self.queue_pivot(turn);
                cell / 2 + (cells - 1) * cell
            }
            (turn, Place::Centre) => {
                if turn != Rel::Front {
                    self.queue_pivot(turn);
                }
                cell / 2 + (cells - 1) * cell
            }
        };
        if end == End::Stop {
            straight_um += cell / 2;
        }
        if straight_um > 0 {
            let (top, turn) = self.cruise();
            let last = match end {
                End::Cruise => top,
                End::Turn => turn,
                End::Stop => 0,
            };
            self.queue_straight(straight_um, top, last, end != End::Stop, end == End::Stop);
        }
        self.place = if end == End::Stop {
            Place::Centre
        } else {
            Place::Edge
        };
    }

    fn queue_straight(&mut self, um: u64, top: u16, end: u16, decide: bool, align: bool) {
        let leg = Leg {
            steps: self.straight_steps(um),
            forward: true,
            profile: Profile::Ramp { top, end },
        };
        self.push(Segment {
            legs: [leg, leg],
            decide,
            straight: true,
            align,
        });
    }

    /// Half a cell on to the centre, to rest, aligned on a front wall.
    fn queue_stop(&mut self) {
        let (top, _) = self.cruise();
        self.queue_straight(self.cfg.cell_mm as u64 * 500, top, 0, false, true);
        self.place = Place::Centre;
    }

    /// A stop from cruise speed in the fewest steps the table allows.
    fn queue_brake(&mut self) {
        let (top, _) = self.cruise();
        let v = self.cfg.search_speed as u64;
        let steps = v * v / (2 * self.cfg.search_accel.max(1) as u64) + 1;
        self.queue_straight(steps * self.cfg.step_nm as u64 / 1000, top, 0, false, false);
        self.place = Place::Centre;
    }

    /// A continuous 90° turn at the current speed, to (nearly) the next
    /// cell's edge: its radius is drawn in by the calibrated inset.
    fn queue_arc(&mut self, turn: Rel) {
        let (r1, r2) = turn_radii(&self.cfg);
        let inset = self.cfg.turn_inset_um as u64;
        let (r1, r2) = (r1.saturating_sub(inset), r2.saturating_sub(inset));
        let (inner, outer) = (
            self.steps(quarter_circle(r1)).max(1),
            self.steps(quarter_circle(r2)).max(1),
        );
        let (_, speed) = self.cruise();
        let outer_leg = Leg {
            steps: outer,
            forward: true,
            profile: Profile::Ramp {
                top: speed,
                end: speed,
            },
        };
        // The inner wheel's speed ramps over a fifth of its steps at each
        // end; the scale in between makes both wheels finish together:
        // 2·Σ(1 + (S−1)k/r) + (n − 2r)·S = N gives S = (N − r + 1)/(n − r + 1).
        let ramp = (inner / 5).max(1);
        let inner_leg = Leg {
            steps: inner,
            forward: true,
            profile: Profile::Scaled {
                num: (outer - ramp + 1) as u16,
                den: (inner - ramp + 1) as u16,
                ramp: ramp as u16,
            },
        };
        let legs = if turn == Rel::Left {
            [inner_leg, outer_leg]
        } else {
            [outer_leg, inner_leg]
        };
        self.push(Segment {
            legs,
            decide: false,
            straight: false,
            align: false,
        });
        self.place = Place::Edge;
    }

    /// Turning in place by `turn` (from rest, to rest).
    fn queue_pivot(&mut self, turn: Rel) {
        let quarter = self.steps(quarter_circle(self.cfg.track_um as u64 / 2));
        let top = if self.fast_table {
            self.idx.fast_pivot
        } else {
            self.idx.pivot
        };
        let steps = quarter * turn.quarter_turns();
        // Left turns (and 180°) run the left wheel back.
        let left_back = turn != Rel::Right;
        let leg = |forward| Leg {
            steps,
            forward,
            profile: Profile::Ramp { top, end: 0 },
        };
        self.push(Segment {
            legs: [leg(!left_back), leg(left_back)],
            decide: false,
            straight: false,
            align: false,
        });
        self.place = Place::Centre;
    }

    fn push(&mut self, seg: Segment) {
        debug_assert!(self.queue_len < QUEUE, "motion queue overflow");
        if self.queue_len < QUEUE {
            self.queue[(self.queue_start + self.queue_len) % QUEUE] = Some(seg);
            self.queue_len += 1;
        }
    }

    fn take(&mut self, m: usize) -> Option<Segment> {
        if self.taken[m] >= self.queue_len {
            return None;
        }
        let seg = self.queue[(self.queue_start + self.taken[m]) % QUEUE];
        self.taken[m] += 1;
        while self.taken[0] > 0 && self.taken[1] > 0 {
            self.queue_start = (self.queue_start + 1) % QUEUE;
            self.queue_len -= 1;
            self.taken[0] -= 1;
            self.taken[1] -= 1;
        }
        seg
    }

    /// Starts the next queued leg of `motor`, or stops it.
    fn begin_next<B: Board>(&mut self, motor: Motor, hw: &mut B) {
        let m = motor as usize;
        // A change still being confirmed belongs to the segment it was seen in.
        self.pending = None;
        match self.take(m) {
            Some(seg) => {
                if seg.align {
                    self.aligned = false;
                }
                self.current[m] = Some(seg);
                if !seg.straight {
                    // A posture correction belongs to the straight it was for.
                    self.drives[m].cancel_correction();
                }
                let (_, turn) = self.cruise();
                let counts = self.drives[m].begin(seg.legs[m], self.table(), turn);
                hw.arm(motor, Some(counts));
            }
            None => {
                self.drives[m].halt();
                hw.arm(motor, None);
            }
        }
    }

    /// Starts idle motors on queued legs.
    fn kick<B: Board>(&mut self, hw: &mut B) {
        for motor in [Motor::Left, Motor::Right] {
            if self.current[motor as usize].is_none() && self.drives[motor as usize].leg().is_none()
            {
                self.begin_next(motor, hw);
            }
        }
    }

    fn both(&self, f: impl Fn(&Segment) -> bool) -> bool {
        self.current.iter().all(|s| s.as_ref().is_some_and(&f))
    }

    /// Thesis §4.1: with a front wall ahead the diagonals see it and are
    /// ignored; with both side walls the diagonals say which is too close;
    /// with one side wall that side's sensor alone says "too far". One
    /// motor's timer then skips one step.
    fn correct_posture(&mut self) {
        if !self.both(|s| s.straight && !s.align) {
            return;
        }
        let [l, dl, f, dr, r] = self.levels;
        // The diagonals see a front wall only once it is near (at the last
        // part of the cell that it closes).
        let diagonals = f & FRONT_EDGE == 0;
        // Too close to a wall, the side sensor sees it near as well: a
        // diagonal that says "close" alone is not believed (a stuck
        // receiver, a glint).
        let close_l = diagonals && dl & DIAG_CLOSE != 0 && l == SIDE_NEAR;
        let close_r = diagonals && dr & DIAG_CLOSE != 0 && r == SIDE_NEAR;
        let steer_right = close_l || (r == SIDE_FAR && l != SIDE_FAR);
        let steer_left = close_r || (l == SIDE_FAR && r != SIDE_FAR);
        // The receivers are noisy: a correction needs the same request in
        // DEBOUNCE samples in a row.
        let want: i8 = match (steer_left, steer_right) {
            (true, false) => -1,
            (false, true) => 1,
            _ => 0,
        };
        if want != 0 && want == self.request.0 {
            self.request.1 = self.request.1.saturating_add(1);
        } else {
            self.request = (want, 1);
        }
        if want == 0 || self.request.1 < DEBOUNCE || self.since_skip < self.cfg.posture_gap {
            return;
        }
        let motor = if want < 0 { Motor::Left } else { Motor::Right };
        let m = motor as usize;
        // The thesis skips a whole step. Faster than the search speed a
        // skipped pulse would jolt the rotor out of step, so the step is
        // dropped smoothly: eight intervals each 1/8 longer, one step fewer,
        // only while cruising (so that the leg still ends on time and both
        // wheels start their next legs together).
        let fast =
            self.drives[m].counts_now(self.table()) < self.cfg.timer_hz / self.cfg.search_speed;
        let done = if fast {
            let d = &mut self.drives[m];
            let lagged = d.cruising(8) && d.lag(8);
            if lagged {
                d.set_remaining(d.remaining() - 1);
            }
            lagged
        } else {
            self.drives[m].skip_next()
        };
        if done {
            self.since_skip = 0;
            // One step fewer shortens the centre's travel by half a step:
            // every second one, both legs get a step more.
            self.half_steps_owed += 1;
            if self.half_steps_owed == 2 {
                self.half_steps_owed = 0;
                for d in &mut self.drives {
                    d.set_remaining(d.remaining() + 1);
                }
            }
        }
    }

    /// On a straight, a side sensor that starts or stops seeing a wall is
    /// at a post's face, and a front sensor that first reports
    /// [`FRONT_EDGE`] is a known distance from the wall: the distance to
    /// the next cell edge is then known. Once the change has held for
    /// [`DEBOUNCE`] samples, the legs' remaining steps are set to it
    /// (within 15 mm), less the steps made meanwhile.
    fn align_on_wall_edges(&mut self) {
        let mut changed = [false; 3];
        for (k, &i) in [0, 2, 4].iter().enumerate() {
            let change = self.state_of(&self.previous, i) != self.state_of(&self.levels, i);
            // Only a change from a state that had held counts: a sensor
            // coming back from a dropout is not at a post.
            changed[k] = change && self.held[k] >= DEBOUNCE;
            self.held[k] = if change {
                1
            } else {
                self.held[k].saturating_add(1)
            };
        }
        if !self.both(|s| s.straight && !s.align) {
            return;
        }
        for (k, i) in [(0, 0), (2, 4)] {
            if changed[k] {
                let edge = if self.state_of(&self.levels, i) {
                    self.cfg.edge_at_wall_start_um
                } else {
                    self.cfg.edge_at_wall_end_um
                };
                self.watch(i, edge, false);
            }
        }
        if changed[1] && self.state_of(&self.levels, 2) {
            self.watch(2, self.cfg.edge_at_front_um, false);
        }
    }

    /// What a sensor's code says for alignment: a wall seen (side
    /// sensors), [`FRONT_EDGE`] (front).
    fn state_of(&self, codes: &[u8; SENSORS], sensor: usize) -> bool {
        if sensor == 2 {
            codes[2] & FRONT_EDGE != 0
        } else {
            codes[sensor] != SIDE_NONE
        }
    }

    /// A change of `sensor` to confirm; it replaces one still being
    /// confirmed.
    fn watch(&mut self, sensor: usize, distance_um: u32, stop: bool) {
        self.pending = Some(Pending {
            sensor,
            distance_um,
            odometer: self.odometer,
            state: stop || self.state_of(&self.levels, sensor),
            held: 0,
            stop,
        });
    }

    /// Counts a pending change's samples, drops it when its sensor no
    /// longer agrees or its straight has ended, and applies it once it has
    /// held for [`DEBOUNCE`] samples.
    fn confirm_pending(&mut self) {
        let Some(mut p) = self.pending else { return };
        let holds = if p.stop {
            self.levels[2] & FRONT_NEAR != 0 && self.both(|s| s.align)
        } else {
            self.both(|s| s.straight && !s.align)
                && self.state_of(&self.levels, p.sensor) == p.state
        };
        if !holds {
            if p.stop {
                // A glint: the next "wall near" is watched again.
                self.aligned = false;
            }
            self.pending = None;
            return;
        }
        p.held += 1;
        if p.held < DEBOUNCE {
            self.pending = Some(p);
            return;
        }
        self.pending = None;
        let step = self.cfg.step_nm as i64;
        let moved = self.odometer.wrapping_sub(p.odometer) as i64 * step;
        let left_now = p.distance_um as i64 * 1000 - moved;
        if p.stop {
            let left = ((left_now.max(0) + step / 2) / step).max(1) as u32;
            for d in &mut self.drives {
                d.set_remaining(left);
            }
            return;
        }
        let cell_nm = self.cfg.cell_mm as i64 * 1_000_000;
        let left_nm = self.drives[0].remaining() as i64 * step;
        let to_edge = match left_nm % cell_nm {
            0 => cell_nm,
            r => r,
        };
        let error = left_now - to_edge;
        if left_now <= 0 || error.abs() > 15_000_000 || left_nm + error < 0 {
            return;
        }
        let shift = (error + error.signum() * step / 2) / step;
        for d in &mut self.drives {
            // Never so short that the leg cannot slow down in time.
            let least = d.braking_steps() as i64 + 1;
            let r = (d.remaining() as i64 + shift).max(least.min(d.remaining() as i64));
            d.set_remaining(r.max(1) as u32);
        }
    }

    /// On a stopping straight, the first "wall near" from the front sensor
    /// (once confirmed) fixes the distance left to the stop point.
    fn align_on_front_wall(&mut self) {
        if self.aligned || self.levels[2] & FRONT_NEAR == 0 || !self.both(|s| s.align) {
            return;
        }
        self.aligned = true;
        self.watch(2, self.cfg.align_um, true);
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use crate::maze::{Cell, CellSet, Dir};
    use crate::search::Strategy;

    /// The thesis robot's firmware constants as the default robot file sets them.
    pub(crate) const CFG: Config = Config {
        timer_hz: 50_000_000,
        step_nm: 785_398,
        track_um: 72_000,
        cell_mm: 180,
        search_accel: 1000,
        search_speed: 450,
        fast_accel: 4000,
        fast_top_speed: 2000,
        fast_turn_speed: 600,
        pivot_speed: 300,
        turn_straight_um: 0,
        turn_inset_um: 0,
        turn_lag_um: 0,
        search_continuous_turns: true,
        fast_continuous_turns: true,
        align_um: 26_000,
        edge_at_front_um: 16_000,
        edge_at_wall_end_um: 39_000,
        edge_at_wall_start_um: 51_000,
        posture_gap: 12,
        reserve_ms: 60_000,
        search_trips: 4,
        fast_runs: 1,
        time_limit_ms: 900_000,
    };

    #[derive(Default)]
    struct Bench {
        steps: [i64; 2],
        armed: [Option<u32>; 2],
    }

    impl Board for Bench {
        fn pulse(&mut self, motor: Motor, forward: bool) {
            self.steps[motor as usize] += if forward { 1 } else { -1 };
        }
        fn arm(&mut self, motor: Motor, counts: Option<u32>) {
            self.armed[motor as usize] = counts;
        }
        fn millis(&self) -> u32 {
            0
        }
    }

    fn corridor_firmware(tables: &Tables) -> Firmware<'_> {
        let mut goals = CellSet::new();
        goals.insert(Cell::new(0, 3));
        let search = SearchConfig {
            width: 4,
            height: 4,
            start: Cell::new(0, 0),
            heading: Dir::North,
            goals,
            strategy: Strategy::FloodFrl,
        };
        Firmware::new(CFG, tables, &search).unwrap()
    }

    #[test]
    fn the_firmware_fits_the_ram_beside_its_stack() {
        let size = core::mem::size_of::<Firmware<'static>>();
        std::println!("firmware: {size} bytes");
        assert!(size <= 6 * 1024 + 512, "firmware takes {size} bytes");
    }

    #[test]
    fn a_straight_start_drives_half_a_cell_to_the_first_decision() {
        let tables = Tables::new(&CFG);
        let mut fw = corridor_firmware(&tables);
        let mut hw = Bench::default();
        // Side walls both sides, nothing ahead.
        fw.on_sensors([SIDE_NEAR, 0, 0, 0, SIDE_NEAR]);
        fw.start(&mut hw);
        assert_eq!(fw.state(), RunState::Search);
        let mut ticks = 0;
        // Run only the left motor's interrupts up to the first decision.
        while !fw.decide_now && ticks < 10_000 {
            fw.on_timer(Motor::Left, &mut hw);
            ticks += 1;
        }
        // 90 mm is 114.6 steps; the decision comes LOOKAHEAD steps early.
        assert_eq!(hw.steps[0], 115 - LOOKAHEAD as i64);
    }

    #[test]
    fn walls_are_the_majority_of_the_last_sixteen_samples() {
        let tables = Tables::new(&CFG);
        for (dropouts, fault) in [(0, false), (8, false), (9, true)] {
            let mut fw = corridor_firmware(&tables);
            let mut hw = Bench::default();
            // The left receiver drops out in `dropouts` of 16 samples.
            for k in 0..16 {
                let left = if k < dropouts { SIDE_NONE } else { SIDE_NEAR };
                fw.on_sensors([left, 0, 0, 0, SIDE_NEAR]);
            }
            fw.start(&mut hw);
            let want = if fault {
                (RunState::Done, Some(Outcome::SensorFault))
            } else {
                (RunState::Search, None)
            };
            assert_eq!((fw.state(), fw.outcome()), want, "{dropouts} dropouts");
            // A faulty start arms no motor.
            assert_eq!(hw.armed.iter().any(Option::is_some), !fault);
        }
    }

    #[test]
    fn the_start_key_during_a_run_is_a_touch_and_the_search_goes_on_from_the_start() {
        let tables = Tables::new(&CFG);
        let mut fw = corridor_firmware(&tables);
        let mut hw = Bench::default();
        fw.on_sensors([SIDE_NEAR, 0, 0, 0, SIDE_NEAR]);
        fw.start(&mut hw);
        let mut ticks = 0;
        while fw.brain().position() == Cell::new(0, 0) && ticks < 100_000 {
            for m in [Motor::Left, Motor::Right] {
                fw.on_timer(m, &mut hw);
            }
            fw.poll(&mut hw);
            ticks += 1;
        }
        assert_eq!(fw.brain().position(), Cell::new(0, 1));
        // The handler puts it back: at the start, facing north, searching
        // on (the walls of the last cells read are forgotten, see Brain::restart).
        fw.start(&mut hw);
        assert_eq!(fw.state(), RunState::Search);
        assert_eq!(fw.brain().heading(), Dir::North);
        let maze = fw.brain().maze();
        assert_eq!(maze.side(Cell::new(0, 0), Dir::West), crate::Side::Wall);
        assert_eq!(
            fw.brain().position(),
            Cell::new(0, 1),
            "it has decided again"
        );
    }
}
