//! What a competition in the twin measured: each timed run, and the whole
//! competition with how it ended.

use serde::Serialize;

use firmware_core::Outcome;

use super::injector::Injected;
use super::mcu::McuReport;
use super::turns::TurnReport;
use crate::physics::world::Pose;
use crate::study::bound::Piece;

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
    /// For a fast run: the least time physics allows along the path it
    /// drove (`study::bound`), s.
    pub bound_s: Option<f64>,
    /// For a fast run: the same at the robot's grip margin (its share of
    /// the grip and of the pull-out torque), the firmware's own envelope, s.
    pub margin_bound_s: Option<f64>,
    /// For a fast run: its time, its envelope's and its bound's in each
    /// kind of cell it drove.
    pub split: Option<TimeSplit>,
}

/// A fast run's time in the cells between the start and the goal, by the
/// kind of cell: where it is slower than its envelope.
#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct TimeSplit {
    /// Cells driven straight through.
    pub straight: CellTimes,
    /// 90° turns with straight cells (or the start or goal) either side.
    pub turn: CellTimes,
    /// 90° turns next to another (staircases).
    pub staircase: CellTimes,
}

/// The time spent in some of a fast run's cells.
#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct CellTimes {
    /// The cells.
    pub cells: u32,
    /// The run's time in them, s.
    pub run_s: f64,
    /// The envelope's (the bound at the robot's grip margin), s.
    pub envelope_s: f64,
    /// The bound's, s.
    pub bound_s: f64,
}

impl TimeSplit {
    /// The split of a run that spent `run_s` in each cell of `pieces`,
    /// where its envelope spent `envelope_s` and its bound `bound_s`.
    pub fn new(pieces: &[Piece], run_s: &[f64], envelope_s: &[f64], bound_s: &[f64]) -> TimeSplit {
        let mut split = TimeSplit::default();
        for (i, piece) in pieces.iter().enumerate() {
            let part = match piece {
                Piece::Straight => &mut split.straight,
                Piece::Turn => &mut split.turn,
                Piece::Staircase => &mut split.staircase,
            };
            part.cells += 1;
            part.run_s += run_s.get(i).copied().unwrap_or(0.0);
            part.envelope_s += envelope_s.get(i).copied().unwrap_or(0.0);
            part.bound_s += bound_s.get(i).copied().unwrap_or(0.0);
        }
        split
    }

    /// This split and `other`, kind by kind.
    pub fn plus(&self, other: &TimeSplit) -> TimeSplit {
        let add = |a: CellTimes, b: CellTimes| CellTimes {
            cells: a.cells + b.cells,
            run_s: a.run_s + b.run_s,
            envelope_s: a.envelope_s + b.envelope_s,
            bound_s: a.bound_s + b.bound_s,
        };
        TimeSplit {
            straight: add(self.straight, other.straight),
            turn: add(self.turn, other.turn),
            staircase: add(self.staircase, other.staircase),
        }
    }

    /// Each kind with its name.
    pub fn parts(&self) -> [(&'static str, CellTimes); 3] {
        [
            ("straights", self.straight),
            ("turns", self.turn),
            ("staircases", self.staircase),
        ]
    }
}

impl RunReport {
    /// The run's time over its bound, if it has one.
    pub fn over_bound(&self) -> Option<f64> {
        self.bound_s.map(|b| self.time_s / b)
    }
}

/// The firmware's count of its side receivers' readings of the walls the
/// search found (at its decisions), and whether that made it guard its
/// fast runs (a profile's `dropout_guard`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ReceiversReport {
    /// Wall-level readings of side walls the vote found.
    pub wall_reads: u32,
    /// Those that missed the wall.
    pub missed: u32,
    /// The fast runs drove guarded.
    pub guarded: bool,
}

impl From<firmware_core::Receivers> for ReceiversReport {
    fn from(r: firmware_core::Receivers) -> ReceiversReport {
        ReceiversReport {
            wall_reads: r.reads.into(),
            missed: r.missed.into(),
            guarded: r.guarded,
        }
    }
}

impl ReceiversReport {
    /// The share of the readings that missed, if any were made.
    pub fn missed_share(&self) -> Option<f64> {
        (self.wall_reads > 0).then(|| self.missed as f64 / self.wall_reads as f64)
    }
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
    /// How the main loop kept up with the motors.
    pub mcu: McuReport,
    /// What the side receivers read of the walls the search found, and
    /// whether the fast runs were guarded for it.
    pub receivers: ReceiversReport,
    /// Best run score, s.
    pub best_score_s: Option<f64>,
    /// Every turn of every run, when asked for (`--turns`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub turns: Vec<TurnReport>,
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

    /// [`TwinReport::ok`], and no wall contact, no lost step, no touch.
    pub fn clean(&self) -> bool {
        self.ok() && self.contacts == 0 && self.lost_steps == 0 && self.touches == 0
    }
}

impl TwinReport {
    /// The report of a competition about to start.
    pub(super) fn new(
        maze: String,
        robot: String,
        algorithm: &'static str,
        seed: u64,
        known_walls: firmware_core::Maze,
    ) -> TwinReport {
        TwinReport {
            maze,
            robot,
            algorithm,
            seed,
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
            mcu: McuReport::default(),
            receivers: ReceiversReport::default(),
            best_score_s: None,
            turns: Vec::new(),
            trajectory: Vec::new(),
            known_walls,
        }
    }

    /// Why the competition failed when nothing failed on the way: how the
    /// firmware ended (`outcome`), the runs timed, the fast runs made
    /// (`fast_runs_done` of `fast_runs`).
    pub(super) fn conclude(&mut self, outcome: Option<Outcome>, fast_runs: u8, fast_runs_done: u8) {
        if self.failure.is_none() {
            self.failure = match outcome {
                Some(Outcome::Solved) if self.runs.is_empty() => {
                    Some("the search ended without entering the goal".into())
                }
                Some(Outcome::Solved) => None,
                // A navigator's run ends when it says so.
                Some(Outcome::Navigated) => None,
                Some(Outcome::SensorFault) => Some(
                    "the search ended: sensor fault (at the start key the sensors did not see walls \
                     left and right and an opening ahead, as the rules build the start cell: a \
                     receiver is stuck, or the maze's start cell breaks that rule)"
                        .into(),
                ),
                Some(o) => Some(format!("the search ended: {}", o.name())),
                None => Some("the search did not finish in the time limit".into()),
            };
        }
        if self.failure.is_none() && self.fast_path_followed == Some(false) {
            self.failure = Some("a fast run left the brain's planned path".into());
        }
        if self.failure.is_none() && fast_runs > 0 && fast_runs_done == 0 {
            self.failure = Some("no fast run was made".into());
        }
    }
}
