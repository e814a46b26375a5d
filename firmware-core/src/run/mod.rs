//! The run state machine: search run, fast runs and the way home, driven by
//! the board's interrupts (see [`crate::board`] for the entry points).
//!
//! Motion is planned between cell edges: the mouse is "in" a cell from the
//! moment it crosses the cell's entry edge, where it reads the cell's walls
//! and the brain decides. A straight is a whole number of cells; a 90° turn
//! is a continuous quarter circle of half a cell's radius inside the cell
//! (outer wheel at speed, inner wheel at K = R1/R2 of it, §4.3); a 180° turn
//! drives to the cell's centre, stops (aligned on the front wall), pivots
//! and drives back out. Runs begin and end at rest at a cell centre.
//!
//! This file holds the state machine, one function per state; `moves`
//! turns moves into motor legs, `motors` runs the legs from the queue,
//! `sensing` reads the walls and corrects the posture, `fast_runs`
//! starts and follows the fast runs and the way home.

mod fast_runs;
mod motors;
mod moves;
mod sensing;

use crate::board::{Board, SENSORS};
use crate::brain::{Brain, Decision, MotionLimits, Move, Outcome, Phase, SearchConfig};
use crate::config::{Config, FirmwareError, Tables};
use crate::maze::Rel;
use crate::motion::motor::{Drive, Motor};
use crate::motion::queue::{MotionQueue, Segment};
use crate::navigator::Navigator;
use crate::work::Work;
use moves::{End, Place};
use sensing::Pending;

/// Steps before a cell edge at which the walls are read and the brain
/// decides, so that the next move is queued before the edge.
const LOOKAHEAD: u32 = 8;

/// Time, µs per cell of the maze, a search's decision is given before the
/// edge at least: its floods grow with the maze, and on a 32 × 32 maze a
/// decision took up to 12.1 ms, where at 650 steps/s the eight steps of
/// [`LOOKAHEAD`] are 12.3 ms (a motor ran dry on `japan2024hef`); 15 µs a
/// cell gives it 15.4 ms, and a 16 × 16 maze's 3.8 ms leaves the eight
/// steps. Each step more is one the vote loses: with 20 ms on every maze
/// (13 steps at 650 steps/s) the 42-maze sample at 20 % dropouts was
/// clean in 150 of 164 runs, with 15 ms (ten steps) in 157, the build
/// otherwise the same.
const DECISION_US_PER_CELL: u32 = 15;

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

impl RunState {
    /// The run state as reports name it.
    pub const fn name(self) -> &'static str {
        match self {
            RunState::Idle => "before the start",
            RunState::Search => "in the search run",
            RunState::Homing => "stopping at the start",
            RunState::FastRun => "in a fast run",
            RunState::Returning => "on the way home",
            RunState::Done => "after the runs",
        }
    }
}

/// Acceleration-table indexes of the speeds the runs use.
#[derive(Clone, Copy)]
struct Indexes {
    search: u16,
    search_turn: u16,
    pivot: u16,
    fast_top: u16,
    fast_sprint: u16,
    fast_turn: u16,
    fast_stair_turn: u16,
    fast_pivot: u16,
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
    queue: MotionQueue,
    fast_table: bool,
    place: Place,
    /// Each receiver's code: its levels read in this period or the last.
    levels: [u8; SENSORS],
    previous: [u8; SENSORS],
    /// Each receiver's levels as last read, however long ago.
    read: [u8; SENSORS],
    /// Each receiver's levels as read the time before.
    read_before: [u8; SENSORS],
    /// The settings asked for in the period under way, and (as bits) in
    /// the one before.
    asked: [u8; SENSORS],
    fired_before: [u8; SENSORS],
    /// Modulation periods since power-up (the schedule's phase).
    periods: u8,
    /// Per wall sensor (left, front, right), one bit per wall reading
    /// (newest lowest): a wall seen.
    seen: [u32; 3],
    /// Wall readings in each of `seen` (at most [`sensing::VOTE`]).
    samples: [u8; 3],
    /// Whether the sensors see the cell the mouse is about to enter (or
    /// the one it stands in): the vote counts from when they began to.
    voting: bool,
    /// The same for the front sensor, which after a search clothoid sees
    /// the next cell's front wall before the side sensors see its sides.
    front_voting: bool,
    /// The start key was pressed: the vote at rest is being taken.
    starting: bool,
    /// Left-motor steps issued since power-up (the odometer that times a
    /// sensor change that is still being confirmed).
    odometer: u32,
    /// The front wall's edge distance was seen on this straight.
    front_fixed: bool,
    /// The odometer at the last position fix on this straight.
    fixed_at: Option<u32>,
    /// Periods the front's edge level was seen on the last 21 mm of the
    /// straight to the cell edge (kept through the lead-in after it).
    edge_seen: u8,
    /// A post's face or the front wall's distance seen, not yet confirmed.
    pending: Option<Pending>,
    /// Samples the alignment state of the left, front and right sensors
    /// has held.
    held: [u8; 3],
    /// Per side sensor (left, right): its last change was a wall that
    /// ended after it had held, and the wall readings since that change.
    wall_end: [(bool, u8); 2],
    /// The last post face each side sensor (U1, U5) passed on this
    /// straight: what it sees since, and the odometer then.
    faces: [Option<(bool, u32)>; 2],
    /// Posture corrections owed to the heading the side sensors measured
    /// at a post line (+ to the right).
    heading_owed: i8,
    /// Posture corrections the receivers asked for on this straight of a
    /// fast run, net (+ to the right): the heading they have turned the
    /// mouse by.
    steered: i8,
    /// The corrections to one side since the mouse left its line.
    episode: sensing::Episode,
    /// Each diagonal receiver (left, right), watched for being stuck.
    diagonals: [sensing::Diagonal; 2],
    decide_now: bool,
    next_move: Option<Move>,
    /// Cells of the move queued last: the straight before the next turn
    /// (outside fast runs less a continuous turn's own cell).
    last_cells: u8,
    since_correction: u16,
    half_steps_owed: u8,
    request: (i8, u8),
    aligned: bool,
    residual_nm: i32,
    facing_out: bool,
    fast_runs_done: u8,
    timing: Timing,
    /// A motor ran dry since the last release (one stall is counted once).
    stalled: bool,
    /// The side receivers' readings of the walls the vote found at the
    /// search's decisions, and those that missed ([`Receivers`]).
    wall_reads: (u16, u16),
    /// The fast runs are guarded against dropouts ([`Receivers`]).
    guarded: bool,
}

/// What the side receivers read of the walls the vote found at the
/// search's decisions: a healthy receiver sees such a wall in every
/// reading, one that drops out misses it in about its share of them.
/// Past 32 768 readings both counts are halved: the share is kept, and
/// recent readings weigh more.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Receivers {
    /// Wall-level readings of side walls the vote found.
    pub reads: u16,
    /// Those that missed the wall.
    pub missed: u16,
    /// The fast runs were guarded: the missed share was over the
    /// profile's `dropout_guard_permille`, and they drive with
    /// corrections only while cruising, sprinting to
    /// `guarded_sprint_speed`.
    pub guarded: bool,
}

/// How the main loop kept up with the motors.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Timing {
    /// Times the main loop released decided motion to the motors.
    pub releases: u32,
    /// Times a motor ran out of motion while the main loop still owed it
    /// some (a decision asked for, or decided and not yet released): the
    /// motor stops where it is and starts again from rest.
    pub stalls: u32,
    /// At the last release, the motor nearest the end of its motion and
    /// the steps it had left (None when both were at rest): the deadline
    /// margin, in steps.
    pub slack: Option<(Motor, u32)>,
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
            || cfg.search_turn_speed == 0
            || cfg.fast_top_speed == 0
            || cfg.fast_turn_speed == 0
            || cfg.fast_stair_turn_speed == 0
            || cfg.fast_stair_turn_speed > cfg.fast_turn_speed
            || cfg.fast_sprint_speed < cfg.fast_top_speed
            || (cfg.dropout_guard_permille > 0
                && (cfg.guarded_sprint_speed as u32) < cfg.fast_top_speed)
            || cfg.pivot_speed == 0
        {
            return Err(FirmwareError::Geometry);
        }
        let brain = Brain::new(search).map_err(FirmwareError::Search)?;
        let f = cfg.timer_hz;
        let idx = Indexes {
            search: tables.search.index_for(f, cfg.search_speed),
            search_turn: tables.search.index_for(f, cfg.search_turn_speed),
            pivot: tables.search.index_for(f, cfg.pivot_speed),
            fast_top: tables.fast.index_for(f, cfg.fast_top_speed),
            fast_sprint: tables.fast.index_for(f, cfg.fast_sprint_speed),
            fast_turn: tables.fast.index_for(f, cfg.fast_turn_speed),
            fast_stair_turn: tables.fast.index_for(f, cfg.fast_stair_turn_speed),
            fast_pivot: tables.fast.index_for(f, cfg.pivot_speed),
        };
        Ok(Firmware {
            limits: cfg.fast_limits(),
            cfg,
            tables,
            brain,
            idx,
            state: RunState::Idle,
            outcome: None,
            drives: [Drive::default(); 2],
            current: [None; 2],
            queue: MotionQueue::new(),
            fast_table: false,
            place: Place::Centre,
            levels: [0; SENSORS],
            previous: [0; SENSORS],
            read: [0; SENSORS],
            read_before: [0; SENSORS],
            asked: [0; SENSORS],
            fired_before: [0; SENSORS],
            periods: 0,
            seen: [0; 3],
            samples: [0; 3],
            voting: true,
            front_voting: true,
            starting: false,
            odometer: 0,
            front_fixed: false,
            fixed_at: None,
            edge_seen: 0,
            pending: None,
            held: [0; 3],
            wall_end: [(false, 0); 2],
            faces: [None; 2],
            heading_owed: 0,
            decide_now: false,
            next_move: None,
            last_cells: 0,
            since_correction: u16::MAX,
            half_steps_owed: 0,
            request: (0, 0),
            steered: 0,
            episode: sensing::Episode::default(),
            diagonals: [sensing::Diagonal::default(); 2],
            aligned: false,
            residual_nm: 0,
            facing_out: false,
            fast_runs_done: 0,
            timing: Timing::default(),
            stalled: false,
            wall_reads: (0, 0),
            guarded: false,
        })
    }

    /// The receivers' codes as the firmware reads them now (table 4.2; for
    /// a debugger or display).
    pub fn levels(&self) -> [u8; SENSORS] {
        self.levels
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

    /// How the main loop kept up with the motors.
    pub fn timing(&self) -> Timing {
        self.timing
    }

    /// What the side receivers read of the walls at the search's
    /// decisions, and whether the fast runs were guarded for it.
    pub fn receivers(&self) -> Receivers {
        Receivers {
            reads: self.wall_reads.0,
            missed: self.wall_reads.1,
            guarded: self.guarded,
        }
    }

    /// Whether motion has been decided that the next main-loop pass will
    /// release: the main loop owes a pass.
    pub fn pending(&self) -> bool {
        self.queue.held()
    }

    /// The main loop's work since power-up (see [`crate::work`]).
    pub fn work(&self) -> Work {
        self.brain.work()
    }

    /// The start key: the mouse stands at rest at the start cell's centre,
    /// facing its open side. The motors stop; once the receivers have
    /// given a full vote at rest ([`sensing::VOTE`] readings of each wall
    /// level, 77 ms), the main loop reads the start cell's walls and sets
    /// off.
    ///
    /// Pressed again after the start, it is a touch (thesis §5): the
    /// handler has put the mouse back there, and the firmware goes on with
    /// its map: the search where it stopped, else the fast runs still to
    /// make. The rules build the start cell with walls left and right and
    /// open ahead; when the sensors do not see it so, a receiver is faulty
    /// and the mouse stays put ([`Outcome::SensorFault`]).
    pub fn start<B: Board>(&mut self, hw: &mut B) {
        self.halt(hw);
        // What the receivers saw before the key (in the handler's hand)
        // is not the start cell.
        self.samples = [0; 3];
        self.voting = true;
        self.front_voting = true;
        self.starting = true;
    }

    /// The start, once the vote at rest is full: the walls read, then off.
    fn set_off<B: Board>(&mut self, hw: &mut B, nav: Option<&mut dyn Navigator>) {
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
        self.decide(hw, nav);
    }

    /// One pass of the main loop: the motion the last pass decided is
    /// released to the motors, then decisions and run transitions (their
    /// motion waits for the next pass: on the board that is at once, in
    /// the twin after the work's MCU time).
    pub fn poll<B: Board>(&mut self, hw: &mut B) {
        self.poll_with(hw, None);
    }

    /// [`Firmware::poll`] on a navigated run: the search's moves come from
    /// `nav` instead of the brain (see [`crate::navigator`]); the run ends
    /// when it says so, with no fast runs of the firmware's own.
    pub fn poll_navigated<B: Board>(&mut self, hw: &mut B, nav: &mut dyn Navigator) {
        self.poll_with(hw, Some(nav));
    }

    fn poll_with<B: Board>(&mut self, hw: &mut B, mut nav: Option<&mut dyn Navigator>) {
        if self.queue.held() {
            self.release(hw);
        }
        if self.starting {
            if self.samples.iter().any(|&n| n < sensing::VOTE) {
                return;
            }
            self.starting = false;
            let again: Option<&mut dyn Navigator> = match nav {
                Some(ref mut n) => Some(&mut **n),
                None => None,
            };
            self.set_off(hw, again);
        }
        if core::mem::take(&mut self.decide_now) {
            self.decide(hw, nav);
        }
        let idle = self.current.iter().all(Option::is_none) && self.queue.is_empty();
        if !idle {
            return;
        }
        match self.state {
            RunState::Homing => self.next_fast_run(hw),
            RunState::Returning => self.home_again(hw),
            RunState::FastRun => self.fast_run_ended(hw),
            _ => {}
        }
    }

    /// [`RunState::Returning`], at rest in the start cell facing in: turn
    /// to face out.
    fn home_again<B: Board>(&mut self, hw: &mut B) {
        self.state = RunState::Homing;
        self.queue_pivot(Rel::Back);
        self.brain.turn_in_place(Rel::Back);
        self.facing_out = true;
        self.kick(hw);
    }

    /// [`RunState::FastRun`], at rest in the goal: home for another run if
    /// one is owed and time allows, else done.
    fn fast_run_ended<B: Board>(&mut self, hw: &mut B) {
        self.fast_runs_done += 1;
        if self.fast_runs_done < self.cfg.fast_runs && self.time_for_a_run(hw) {
            self.go_home(hw);
        } else {
            self.state = RunState::Done;
        }
    }

    /// A decision point: the mouse is about to enter a cell, whose walls
    /// the sensors see now.
    fn decide<B: Board>(&mut self, hw: &mut B, nav: Option<&mut dyn Navigator>) {
        match self.state {
            RunState::Search => self.decide_search(nav),
            RunState::FastRun | RunState::Returning => self.decide_on_plan(),
            _ => {}
        }
        self.kick(hw);
    }

    /// [`RunState::Search`]: the brain senses the cell and chooses the
    /// next move, or ends the search.
    fn decide_search(&mut self, nav: Option<&mut dyn Navigator>) {
        let walls = self.read_walls();
        self.count_misses(walls);
        self.guard_search_against_dropouts();
        self.brain.sense(walls);
        let decision = match nav {
            None => self.brain.decide(),
            Some(nav) => match nav.next_move(&self.brain) {
                Some(rel) => self.brain.navigate(rel),
                None => Decision::Finished(Outcome::Navigated),
            },
        };
        match decision {
            Decision::Go(mv) => self.queue_move(mv, End::Cruise),
            Decision::Finished(outcome @ (Outcome::Lost | Outcome::Stuck)) => {
                // The map contradicts itself or the sensors: where the
                // mouse is is not known, so no half cell on to a centre,
                // but the shortest stop.
                self.outcome = Some(outcome);
                self.state = RunState::Homing;
                self.queue_brake();
            }
            Decision::Finished(outcome) => self.search_ended(outcome),
        }
    }

    /// The search is over: stop at the next centre and, at the start, face
    /// out for the fast runs.
    fn search_ended(&mut self, outcome: Outcome) {
        self.outcome = Some(outcome);
        self.state = RunState::Homing;
        if self.place == Place::Edge {
            self.queue_stop();
        }
        if self.brain.position() == self.brain.start() {
            // Face out again (entering, the mouse faces in; set down by the
            // handler, it already faces out).
            let turn = self.brain.heading().rel_to(self.brain.start_heading());
            if turn != Rel::Front {
                self.queue_pivot(turn);
                self.brain.turn_in_place(turn);
            }
            self.facing_out = true;
        }
    }

    fn time_for_a_run<B: Board>(&self, hw: &B) -> bool {
        hw.millis().saturating_add(self.cfg.reserve_ms) <= self.cfg.time_limit_ms
    }
}

#[cfg(test)]
mod tests;
