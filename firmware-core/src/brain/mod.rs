//! The maze brain: it decides, cell by cell, where the mouse goes next
//! (thesis §3.5–§3.6), and plans the fast runs.
//!
//! The board senses the walls of the cell the mouse is in ([`Brain::sense`]),
//! asks for the next move ([`Brain::decide`]) and drives it. The brain keeps
//! its own map, the step maps, the dead-end and loop marks of §3.5.3–§3.5.4
//! and the search tree for back-tracking, all in fixed arrays.
//!
//! One file per strategy ([`strategy`] names them and dispatches), and one
//! per shared concern: the frontier, the search tree, the marks, the lost
//! check, the fast-run plans.

mod breadth_first;
mod centripetal;
mod depth_first;
mod fast_run;
mod frontier;
mod lost;
mod marks;
mod optimistic;
pub mod strategy;
mod tree;

pub use fast_run::MotionLimits;
pub use lost::{LOST_CONFLICTS, RECENT};
pub use strategy::Strategy;

use crate::flood::{StepMap, Unknown};
use crate::maze::{Cell, CellSet, Dir, MAX_CELLS, Maze, Rel, Side, SizeError};
use crate::work::Work;

/// Where the search run is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Looking for the goal.
    ToGoal,
    /// `optimal`: exploring cells that may still shorten the path.
    Explore,
    /// `flood-frl`: searching back from the goal towards the start.
    SearchBack,
    /// Returning to the start over known cells.
    ToStart,
    /// Back at the start; the search is over.
    Done,
}

/// How a search ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The goal was reached and the mouse is back at the start.
    Solved,
    /// The known walls prove that no path leads to the goal; the mouse is
    /// back at the start.
    NoPath,
    /// The brain's own map leaves it no way on (it contradicts itself, as
    /// after lost steps or a faulty sensor); the mouse stops where it is.
    Stuck,
    /// The walls seen contradict the map in [`LOST_CONFLICTS`] of the last
    /// [`RECENT`] cells: the mouse is not where the brain believes (lost
    /// steps, slip) or a sensor is faulty. The brain forgets the walls it
    /// read in those cells and its dead-end marks; the mouse stops where it
    /// is.
    Lost,
    /// At the start key the sensors did not see the start cell as the
    /// rules build it (walls left and right, open ahead): a receiver is
    /// stuck or blind. The mouse does not move (the run state machine's
    /// check; the brain never ends so).
    SensorFault,
    /// A move did not fit the motion queue (the run state machine's
    /// check; the brain never ends so): it was not driven, the motion
    /// already queued runs out, and the run ends.
    QueueFull,
    /// A [`crate::Navigator`] ended the run (the run state machine's
    /// outcome; the brain's own search never ends so).
    Navigated,
}

impl Outcome {
    /// The outcome as reports print it.
    pub const fn name(self) -> &'static str {
        match self {
            Outcome::Solved => "solved",
            Outcome::NoPath => "no path",
            Outcome::Stuck => "stuck",
            Outcome::Lost => "lost",
            Outcome::SensorFault => "sensor fault",
            Outcome::QueueFull => "motion queue full",
            Outcome::Navigated => "ended by the navigator",
        }
    }
}

/// One move: turn by `turn`, then drive `cells` cells straight on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Move {
    /// The turn made before driving, relative to the current heading.
    pub turn: Rel,
    /// Cells driven straight after the turn (at least 1).
    pub cells: u8,
}

/// What the brain wants next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decision {
    /// Make this move (the brain has already updated its position).
    Go(Move),
    /// The search is over.
    Finished(Outcome),
}

/// The walls the sensors see around the current cell, relative to the
/// mouse's heading (`true` = a wall).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Walls {
    /// Wall on the left side.
    pub left: bool,
    /// Wall ahead.
    pub front: bool,
    /// Wall on the right side.
    pub right: bool,
}

/// Where the search starts and ends, and how it looks for the goal.
#[derive(Clone, Copy, Debug)]
pub struct SearchConfig {
    /// Maze width in cells.
    pub width: usize,
    /// Maze height in cells.
    pub height: usize,
    /// The start cell.
    pub start: Cell,
    /// The heading at the start.
    pub heading: Dir,
    /// The goal cells (any one of them ends the run).
    pub goals: CellSet,
    /// The search strategy.
    pub strategy: Strategy,
    /// Most start-to-goal trips of the search (at least 1): a trip out
    /// that would begin at the start past it ends the search there.
    pub trips: u8,
}

/// A [`SearchConfig`] the brain cannot use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigError {
    /// The maze size is outside 1..=32 on an axis.
    Size(SizeError),
    /// The start cell is outside the maze.
    StartOutside,
    /// There is no goal cell inside the maze.
    NoGoal,
}

/// Which fast-run plan to follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RouteKind {
    /// The fewest cells from the start to the goal.
    FewestCells,
    /// The least time under the motion limits (straights accelerate, turns
    /// cost time).
    LeastTime,
}

/// The maze-solving brain of the firmware.
#[derive(Clone)]
pub struct Brain {
    maze: Maze,
    goals: CellSet,
    start: Cell,
    strategy: Strategy,
    /// The trip cap, and the trips out begun.
    trips: (u8, u8),
    pos: Cell,
    heading: Dir,
    start_heading: Dir,
    phase: Phase,
    /// One bit per cell sensed (newest lowest): its reading contradicted the map.
    conflicts: u8,
    /// The last cells sensed and the heading they were sensed with.
    recent: [Option<(Cell, Dir)>; RECENT],
    lost: bool,
    no_path: bool,
    cells_to_goal: Option<u32>,
    moves: u32,
    dead: CellSet,
    backtrack_to: Option<Cell>,
    has_parent: CellSet,
    parents: [u8; MAX_CELLS / 4],
    map: StepMap,
    aux: StepMap,
}

/// Tie order for flood strategies: straight on first (fewer turns).
const FRL: [Rel; 4] = [Rel::Front, Rel::Right, Rel::Left, Rel::Back];

impl Brain {
    /// A brain at the start of an unknown maze (only the outer walls known).
    pub fn new(config: &SearchConfig) -> Result<Brain, ConfigError> {
        let maze = Maze::new(config.width, config.height).map_err(ConfigError::Size)?;
        if !maze.contains(config.start) {
            return Err(ConfigError::StartOutside);
        }
        let mut goals = CellSet::new();
        for g in config.goals.iter().filter(|&g| maze.contains(g)) {
            goals.insert(g);
        }
        if goals.is_empty() {
            return Err(ConfigError::NoGoal);
        }
        Ok(Brain {
            maze,
            goals,
            start: config.start,
            strategy: config.strategy,
            trips: (config.trips.max(1), 0),
            pos: config.start,
            heading: config.heading,
            start_heading: config.heading,
            phase: Phase::ToGoal,
            conflicts: 0,
            recent: [None; RECENT],
            lost: false,
            no_path: false,
            cells_to_goal: None,
            moves: 0,
            dead: CellSet::new(),
            backtrack_to: None,
            has_parent: CellSet::new(),
            parents: [0; MAX_CELLS / 4],
            map: StepMap::new(),
            aux: StepMap::new(),
        })
    }

    /// The brain's map of the maze.
    pub fn maze(&self) -> &Maze {
        &self.maze
    }

    /// The start cell.
    pub fn start(&self) -> Cell {
        self.start
    }

    /// The heading at the start (facing the start cell's open side).
    pub fn start_heading(&self) -> Dir {
        self.start_heading
    }

    /// The cell the brain believes the mouse is in.
    pub fn position(&self) -> Cell {
        self.pos
    }

    /// The heading the brain believes the mouse has.
    pub fn heading(&self) -> Dir {
        self.heading
    }

    /// The current phase of the search run.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Cells driven from the start to the first goal cell, once reached.
    pub fn cells_to_goal(&self) -> Option<u32> {
        self.cells_to_goal
    }

    /// The step map of the brain's last flood: steps to the goal while it
    /// searches, to the start on the way home (for a debug port or a
    /// The work the brain's maps and plans have cost since power-up.
    pub fn work(&self) -> Work {
        let mut w = self.map.work();
        w.add(self.aux.work());
        w
    }

    /// display; a least-time plan leaves its own costs here).
    pub fn step_map(&self) -> &StepMap {
        &self.map
    }

    /// Cells marked dead (dead-end corridors and closed loops, §3.5.3–4).
    pub fn dead(&self) -> &CellSet {
        &self.dead
    }

    /// Whether `cell` is a goal cell.
    pub fn is_goal(&self, cell: Cell) -> bool {
        self.goals.contains(cell)
    }

    /// Chooses the next move and updates the believed position to where it
    /// leads, or says that the search is over.
    pub fn decide(&mut self) -> Decision {
        // A new trip out begins at the start (as after a touch): not past
        // the cap.
        if self.pos == self.start && self.phase == Phase::ToGoal && !self.trip_left() {
            self.phase = Phase::Done;
        }
        let before = self.phase;
        let decision = self.decide_here();
        if before == Phase::ToGoal && self.phase != Phase::ToGoal {
            self.trips.1 = self.trips.1.saturating_add(1);
        }
        decision
    }

    /// Whether the trip cap allows another trip out to the goal.
    fn trip_left(&self) -> bool {
        self.trips.1 < self.trips.0
    }

    /// [`Brain::decide`] within the trip cap.
    fn decide_here(&mut self) -> Decision {
        // Each pass either moves, finishes or changes phase; a phase is
        // entered at most once per decision, so this ends.
        if self.lost {
            return Decision::Finished(Outcome::Lost);
        }
        let decision = self.next_decision();
        if decision == Decision::Finished(Outcome::Stuck) {
            // The map contradicts itself: the last readings are suspect.
            self.forget_recent();
        }
        decision
    }

    fn next_decision(&mut self) -> Decision {
        for _ in 0..8 {
            let rel = match self.phase {
                Phase::Done => return Decision::Finished(self.outcome()),
                Phase::ToGoal if self.is_goal(self.pos) => {
                    self.reached_goal();
                    continue;
                }
                Phase::ToGoal => self.step_to_goal(),
                Phase::Explore => self.explore_step(),
                Phase::SearchBack if self.pos == self.start => {
                    // Out again unless proven, and not past the trip cap.
                    self.phase = if self.proven() || !self.trip_left() {
                        Phase::Done
                    } else {
                        Phase::ToGoal
                    };
                    continue;
                }
                Phase::SearchBack => self.search_back_step(),
                Phase::ToStart if self.pos == self.start => {
                    self.phase = Phase::Done;
                    continue;
                }
                Phase::ToStart => {
                    let start = self.start_set();
                    self.map
                        .flood(&self.maze, &start, Unknown::Wall, &CellSet::new());
                    match self
                        .map
                        .downhill(&self.maze, self.pos, self.heading, Unknown::Wall, &FRL)
                    {
                        Some(rel) => Some(rel),
                        None => return Decision::Finished(Outcome::Stuck),
                    }
                }
            };
            match rel {
                Some(rel) => return self.go(rel),
                // The step found no way on: the phase changed; decide again.
                None => continue,
            }
        }
        Decision::Finished(Outcome::Stuck)
    }

    /// A move chosen by a [`crate::Navigator`] instead of the brain: out
    /// of the cell by `rel`, one cell, as [`Brain::decide`] would have
    /// gone (the position updated); into a wall the brain knows,
    /// [`Outcome::Stuck`]. While the brain finds itself lost it refuses
    /// ([`Outcome::Lost`]) as its own search would.
    pub fn navigate(&mut self, rel: Rel) -> Decision {
        if self.lost {
            return Decision::Finished(Outcome::Lost);
        }
        self.go(rel)
    }

    /// The mouse turned in place by `rel` (at rest in a cell).
    pub fn turn_in_place(&mut self, rel: Rel) {
        self.heading = self.heading.turn(rel);
    }

    fn outcome(&self) -> Outcome {
        if self.no_path {
            Outcome::NoPath
        } else {
            Outcome::Solved
        }
    }

    fn go(&mut self, rel: Rel) -> Decision {
        let dir = self.heading.turn(rel);
        match self.maze.neighbour(self.pos, dir) {
            Some(next) if self.maze.side(self.pos, dir) != Side::Wall => {
                self.heading = dir;
                self.pos = next;
                self.moves += 1;
                Decision::Go(Move {
                    turn: rel,
                    cells: 1,
                })
            }
            _ => Decision::Finished(Outcome::Stuck),
        }
    }

    pub(super) fn start_set(&self) -> CellSet {
        let mut s = CellSet::new();
        s.insert(self.start);
        s
    }

    pub(super) fn give_up(&mut self) -> Option<Rel> {
        self.no_path = true;
        self.phase = Phase::ToStart;
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A brain in an unknown 16 × 16 maze with the goal at (7, 7).
    pub(super) fn brain(strategy: Strategy, x: u8, y: u8, heading: Dir) -> Brain {
        let mut goals = CellSet::new();
        goals.insert(Cell::new(7, 7));
        let config = SearchConfig {
            width: 16,
            height: 16,
            start: Cell::new(x, y),
            heading,
            goals,
            strategy,
            trips: 4,
        };
        Brain::new(&config).unwrap()
    }

    /// A corridor north from (0, 0): walls left and right, open ahead.
    pub(super) const CORRIDOR: Walls = Walls {
        left: true,
        front: false,
        right: true,
    };

    #[test]
    fn config_errors_are_reported_not_panicked() {
        let mut goals = CellSet::new();
        goals.insert(Cell::new(20, 20));
        let mut c = SearchConfig {
            width: 16,
            height: 16,
            start: Cell::new(0, 0),
            heading: Dir::North,
            goals,
            strategy: Strategy::Optimal,
            trips: 4,
        };
        assert_eq!(Brain::new(&c).err(), Some(ConfigError::NoGoal));
        c.start = Cell::new(16, 0);
        c.goals.insert(Cell::new(7, 7));
        assert_eq!(Brain::new(&c).err(), Some(ConfigError::StartOutside));
        c.width = 40;
        assert!(matches!(Brain::new(&c).err(), Some(ConfigError::Size(_))));
    }
}
