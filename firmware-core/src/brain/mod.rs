//! The search run: the maze brain that decides, cell by cell, where the
//! mouse goes next (thesis §3.5–§3.6).
//!
//! The board senses the walls of the cell the mouse is in ([`Brain::sense`]),
//! asks for the next move ([`Brain::decide`]) and drives it. The brain keeps
//! its own map, the step maps, the dead-end and loop marks of §3.5.3–§3.5.4
//! and the search tree for back-tracking, all in fixed arrays.

use crate::flood::{StepMap, UNREACHABLE, Unknown};
use crate::maze::{Cell, CellSet, Dir, MAX_CELLS, Maze, Rel, Side, SizeError};
use crate::path::{self, MotionLimits, TimePlan};

/// A search strategy, selectable by name (see [`Strategy::from_name`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Strategy {
    /// Depth-first: prefer straight, then right, then left; back-track
    /// cell by cell along the path.
    Dfs,
    /// Breadth-first: visit the frontier level by level from the start,
    /// walking over known cells between targets.
    Bfs,
    /// Flood + front-right-left: move to the lowest neighbour of the
    /// optimistic step map, ties front, right, left; after the goal search
    /// back to the start and repeat until the path is proven shortest.
    FloodFrl,
    /// Flood + centripetal rule (the thesis' choice): depth-first with the
    /// quadrant table's preference towards the centre; go back to the last
    /// branch cell over the shortest known path.
    FloodCentripetal,
    /// Reach the goal on the optimistic map, then explore only cells that
    /// can still shorten the best known path until the optimistic and
    /// pessimistic shortest paths agree, then return over known cells.
    Optimal,
}

impl Strategy {
    /// Every strategy, in the thesis' order, then `optimal`.
    pub const ALL: [Strategy; 5] = [
        Strategy::Dfs,
        Strategy::Bfs,
        Strategy::FloodFrl,
        Strategy::FloodCentripetal,
        Strategy::Optimal,
    ];

    /// The strategy's name on the command line and in scene files.
    pub const fn name(self) -> &'static str {
        match self {
            Strategy::Dfs => "dfs",
            Strategy::Bfs => "bfs",
            Strategy::FloodFrl => "flood-frl",
            Strategy::FloodCentripetal => "flood-centripetal",
            Strategy::Optimal => "optimal",
        }
    }

    /// The strategy called `name`, if any.
    pub fn from_name(name: &str) -> Option<Strategy> {
        Strategy::ALL.into_iter().find(|s| s.name() == name)
    }
}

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
}

/// Cells whose readings the brain keeps in mind to judge whether it is lost.
pub const RECENT: usize = 4;

/// Readings contradicting the map, among the last [`RECENT`] cells, that
/// make the brain declare itself lost. One is resolved (the later reading
/// wins: a false wall seen once is corrected when it is seen again).
pub const LOST_CONFLICTS: u32 = 2;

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

    /// Records the walls seen from the current cell. The side behind the
    /// mouse is the one it came through, open unless it is the outer wall.
    /// A reading that differs from what the map knew replaces it, and
    /// counts towards [`Outcome::Lost`].
    pub fn sense(&mut self, walls: Walls) {
        let (pos, h) = (self.pos, self.heading);
        let mut conflict = false;
        for (rel, wall) in [
            (Rel::Left, walls.left),
            (Rel::Front, walls.front),
            (Rel::Right, walls.right),
        ] {
            let dir = h.turn(rel);
            let before = self.maze.side(pos, dir);
            conflict |= before != Side::Unknown && (before == Side::Wall) != wall;
            self.maze.set_wall(pos, dir, wall);
        }
        self.conflicts = self.conflicts << 1 | conflict as u8;
        self.recent.rotate_right(1);
        self.recent[0] = Some((pos, h));
        let window = (1u8 << RECENT) - 1;
        if (self.conflicts & window).count_ones() >= LOST_CONFLICTS {
            self.declare_lost();
            return;
        }
        self.mark_dead_end();
        self.mark_closed_loop();
    }

    /// The readings of the last cells cannot be trusted: forget them and
    /// the dead-end marks (which may rest on them), and stop.
    fn declare_lost(&mut self) {
        self.lost = true;
        self.forget_recent();
    }

    /// Forgets the walls read in the last cells and the dead-end marks.
    fn forget_recent(&mut self) {
        for (cell, h) in self.recent.iter_mut().filter_map(Option::take) {
            for rel in [Rel::Left, Rel::Front, Rel::Right] {
                self.maze.forget_wall(cell, h.turn(rel));
            }
        }
        self.dead = CellSet::new();
        self.conflicts = 0;
    }

    /// The handler has put the mouse back in the start cell, facing its
    /// start heading (a touch, thesis §5): the map is kept, and the search
    /// (or the runs) go on from there.
    ///
    /// Something went wrong before the touch, so the walls read in the last
    /// cells are forgotten; when the known walls then no longer hold a path
    /// to the goal, the search looks for the goal again.
    pub fn restart(&mut self) {
        self.forget_recent();
        self.pos = self.start;
        self.heading = self.start_heading;
        self.lost = false;
        self.no_path = false;
        self.backtrack_to = None;
        if self.phase != Phase::ToGoal && self.path_length(Unknown::Wall) == UNREACHABLE {
            self.phase = Phase::ToGoal;
        }
    }

    /// Chooses the next move and updates the believed position to where it
    /// leads, or says that the search is over.
    pub fn decide(&mut self) -> Decision {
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
                Phase::ToGoal => match self.strategy {
                    Strategy::Dfs | Strategy::FloodCentripetal => self.depth_first_step(),
                    Strategy::Bfs => self.breadth_first_step(),
                    Strategy::FloodFrl | Strategy::Optimal => self.optimistic_step_to_goal(),
                },
                Phase::Explore => self.explore_step(),
                Phase::SearchBack if self.pos == self.start => {
                    self.phase = if self.proven() {
                        Phase::Done
                    } else {
                        Phase::ToGoal
                    };
                    continue;
                }
                Phase::SearchBack => {
                    let start = self.start_set();
                    self.map
                        .flood(&self.maze, &start, Unknown::Open, &CellSet::new());
                    self.map
                        .downhill(&self.maze, self.pos, self.heading, Unknown::Open, &FRL)
                }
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

    /// Plans a fast run over the known maze from the current cell (the
    /// maps of the search are reused). Returns the plan's length: cells for
    /// [`RouteKind::FewestCells`], time-cost units (1 ms on classic mazes) for [`RouteKind::LeastTime`];
    /// None when no known path leads to the goal.
    pub fn plan_fast_run(&mut self, kind: RouteKind, limits: &MotionLimits) -> Option<u16> {
        match kind {
            RouteKind::FewestCells => {
                path::plan_fewest(&mut self.map, &self.maze, &self.goals, self.pos)
            }
            RouteKind::LeastTime => TimePlan {
                horizontal: &mut self.map,
                vertical: &mut self.aux,
            }
            .plan(&self.maze, &self.goals, limits, self.pos),
        }
    }

    /// The next move of the planned fast run from the believed position,
    /// which it then updates; None at the goal. `kind` and `limits` must be
    /// those of the last [`Brain::plan_fast_run`].
    pub fn next_fast_move(&mut self, kind: RouteKind, limits: &MotionLimits) -> Option<Move> {
        let mv = match kind {
            RouteKind::FewestCells => {
                path::next_fewest(&self.map, &self.maze, self.pos, self.heading)?
            }
            RouteKind::LeastTime => {
                let plan = TimePlan {
                    horizontal: &mut self.map,
                    vertical: &mut self.aux,
                };
                plan.next(&self.maze, &self.goals, limits, self.pos, self.heading)?
            }
        };
        self.advance(mv)
    }

    /// Ends the search where it stands (the run state machine's limit on
    /// trips); the next decision reports how it ended.
    pub fn end_search(&mut self) {
        self.phase = Phase::Done;
    }

    /// The mouse turned in place by `rel` (at rest in a cell).
    pub fn turn_in_place(&mut self, rel: Rel) {
        self.heading = self.heading.turn(rel);
    }

    /// Plans the way back to the start over known-open sides, fewest cells
    /// (between fast runs). Returns its length; None when no known path
    /// leads there.
    pub fn plan_home(&mut self) -> Option<u16> {
        let start = self.start_set();
        path::plan_fewest(&mut self.map, &self.maze, &start, self.pos)
    }

    /// The next move of the way home planned by [`Brain::plan_home`], which
    /// it then follows; None at the start.
    pub fn next_home_move(&mut self) -> Option<Move> {
        let mv = path::next_fewest(&self.map, &self.maze, self.pos, self.heading)?;
        self.advance(mv)
    }

    /// Moves the believed pose along `mv`.
    fn advance(&mut self, mv: Move) -> Option<Move> {
        self.heading = self.heading.turn(mv.turn);
        for _ in 0..mv.cells {
            self.pos = self.maze.neighbour(self.pos, self.heading)?;
        }
        Some(mv)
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
            Some(next) if !matches!(self.maze.side(self.pos, dir), crate::maze::Side::Wall) => {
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

    fn start_set(&self) -> CellSet {
        let mut s = CellSet::new();
        s.insert(self.start);
        s
    }

    fn reached_goal(&mut self) {
        self.cells_to_goal.get_or_insert(self.moves);
        let proven = self.strategy == Strategy::FloodFrl && self.proven();
        self.phase = match self.strategy {
            Strategy::Optimal => Phase::Explore,
            Strategy::FloodFrl if !proven => Phase::SearchBack,
            _ => Phase::ToStart,
        };
    }

    fn give_up(&mut self) -> Option<Rel> {
        self.no_path = true;
        self.phase = Phase::ToStart;
        None
    }

    /// Shortest start–goal length taking unknown sides as `unknown`.
    fn path_length(&mut self, unknown: Unknown) -> u16 {
        self.aux
            .flood(&self.maze, &self.goals, unknown, &CellSet::new());
        self.aux.get(self.start)
    }

    /// True when the optimistic and pessimistic shortest paths agree.
    fn proven(&mut self) -> bool {
        let pessimistic = self.path_length(Unknown::Wall);
        pessimistic != UNREACHABLE && pessimistic == self.path_length(Unknown::Open)
    }

    fn optimistic_step_to_goal(&mut self) -> Option<Rel> {
        self.map
            .flood(&self.maze, &self.goals, Unknown::Open, &CellSet::new());
        if self.map.get(self.pos) == UNREACHABLE {
            return self.give_up();
        }
        self.map
            .downhill(&self.maze, self.pos, self.heading, Unknown::Open, &FRL)
    }

    /// `optimal` after the goal: go to the nearest cell that could still lie
    /// on a path shorter than the best known one.
    fn explore_step(&mut self) -> Option<Rel> {
        let best = self.path_length(Unknown::Wall);
        if best == UNREACHABLE {
            // The goal was reached, so a known path exists; a map that lost
            // it contradicts itself.
            self.phase = Phase::ToStart;
            return None;
        }
        let none = CellSet::new();
        self.aux
            .flood(&self.maze, &self.goals, Unknown::Open, &none);
        let start = self.start_set();
        self.map.flood(&self.maze, &start, Unknown::Open, &none);
        let mut candidates = CellSet::new();
        for c in self.maze.cells() {
            let (to_goal, from_start) = (self.aux.get(c), self.map.get(c));
            if !self.maze.is_fully_known(c)
                && to_goal != UNREACHABLE
                && from_start != UNREACHABLE
                && (to_goal as u32 + from_start as u32) < best as u32
            {
                candidates.insert(c);
            }
        }
        if candidates.is_empty() {
            self.phase = Phase::ToStart;
            return None;
        }
        self.map
            .flood(&self.maze, &candidates, Unknown::Open, &none);
        let rel = self
            .map
            .downhill(&self.maze, self.pos, self.heading, Unknown::Open, &FRL);
        if rel.is_none() {
            self.phase = Phase::ToStart;
        }
        rel
    }

    /// The preference order at a fork for the depth-first strategies.
    fn fork_order(&self) -> [Rel; 4] {
        const FL: [Rel; 4] = [Rel::Front, Rel::Left, Rel::Right, Rel::Back];
        const FR: [Rel; 4] = FRL;
        const LH: [Rel; 4] = [Rel::Left, Rel::Front, Rel::Right, Rel::Back];
        const RH: [Rel; 4] = [Rel::Right, Rel::Front, Rel::Left, Rel::Back];
        if self.strategy != Strategy::FloodCentripetal {
            return FRL;
        }
        let right = self.pos.x as usize >= self.maze.width() / 2;
        let upper = self.pos.y as usize >= self.maze.height() / 2;
        // The thesis' quadrant table (§3.6), columns N, E, S, W.
        let row = match (right, upper) {
            (true, false) => [FL, LH, RH, FR],
            (true, true) => [LH, RH, FR, FL],
            (false, false) => [FR, FL, LH, RH],
            (false, true) => [RH, FR, FL, LH],
        };
        row[self.heading as usize]
    }

    /// An open neighbour not yet fully known and not marked dead, by the
    /// fork preference.
    fn unexplored_branch(&self, cell: Cell, heading: Dir, order: &[Rel]) -> Option<Rel> {
        order.iter().copied().find(|&rel| {
            let dir = heading.turn(rel);
            self.maze.is_open(cell, dir)
                && self
                    .maze
                    .neighbour(cell, dir)
                    .is_some_and(|n| self.worth_entering(n))
        })
    }

    /// A cell still worth entering: one with unknown sides (not marked
    /// dead), or, while looking for the goal, a goal cell (the mouse must be
    /// in it, however well its walls are known).
    fn worth_entering(&self, cell: Cell) -> bool {
        (!self.maze.is_fully_known(cell) && !self.dead.contains(cell))
            || (self.phase == Phase::ToGoal && self.is_goal(cell))
    }

    fn depth_first_step(&mut self) -> Option<Rel> {
        let order = self.fork_order();
        if let Some(rel) = self.unexplored_branch(self.pos, self.heading, &order) {
            self.backtrack_to = None;
            let dir = self.heading.turn(rel);
            if let Some(next) = self.maze.neighbour(self.pos, dir) {
                self.set_parent(next, dir.opposite());
            }
            return Some(rel);
        }
        if self.strategy == Strategy::Dfs {
            // Back-track along the path, one cell at a time.
            // At the root (the start, as after a touch) the rest of the
            // frontier is reached over known cells.
            return match self.parent(self.pos) {
                Some(dir) => Some(self.heading.rel_to(dir)),
                None => {
                    let frontier = self.frontier();
                    self.step_to_known(&frontier)
                }
            };
        }
        // Centripetal: go back to the last branch cell that still has an
        // unexplored way, over the shortest known path. The target is kept
        // until reached, so that the walk there cannot flip between targets.
        let mut target = CellSet::new();
        if let Some(t) = self.backtrack_to
            && t != self.pos
            && self.unexplored_branch(t, Dir::North, &FRL).is_some()
        {
            target.insert(t);
            return self.step_to_known(&target);
        }
        self.backtrack_to = None;
        let mut cell = self.pos;
        for _ in 0..MAX_CELLS {
            let Some(dir) = self.parent(cell) else { break };
            let Some(up) = self.maze.neighbour(cell, dir) else {
                break;
            };
            cell = up;
            if self.unexplored_branch(cell, Dir::North, &FRL).is_some() {
                target.insert(cell);
                self.backtrack_to = Some(cell);
                break;
            }
        }
        if target.is_empty() {
            target = self.frontier();
        }
        self.step_to_known(&target)
    }

    fn breadth_first_step(&mut self) -> Option<Rel> {
        // `frontier` leaves the distances from the start in `aux`.
        let frontier = self.frontier();
        let level = frontier.iter().map(|c| self.aux.get(c)).min();
        let mut targets = CellSet::new();
        for c in frontier.iter().filter(|&c| Some(self.aux.get(c)) == level) {
            targets.insert(c);
        }
        self.step_to_known(&targets)
    }

    /// The cells worth entering that are reachable over known open sides
    /// (the search frontier). Leaves the known-cell distances from the start
    /// in `aux`.
    fn frontier(&mut self) -> CellSet {
        let start = self.start_set();
        self.aux
            .flood(&self.maze, &start, Unknown::Wall, &CellSet::new());
        let mut set = CellSet::new();
        for c in self.maze.cells() {
            if self.aux.get(c) != UNREACHABLE && self.worth_entering(c) {
                set.insert(c);
            }
        }
        set
    }

    /// One step towards the nearest of `targets` over known open sides (the
    /// last step may enter an unexplored target). Gives up when none is left.
    fn step_to_known(&mut self, targets: &CellSet) -> Option<Rel> {
        if targets.is_empty() {
            return self.give_up();
        }
        self.map
            .flood(&self.maze, targets, Unknown::Wall, &CellSet::new());
        match self
            .map
            .downhill(&self.maze, self.pos, self.heading, Unknown::Wall, &FRL)
        {
            Some(rel) => {
                let dir = self.heading.turn(rel);
                if let Some(next) = self.maze.neighbour(self.pos, dir)
                    && self.worth_entering(next)
                {
                    self.set_parent(next, dir.opposite());
                }
                Some(rel)
            }
            None => self.give_up(),
        }
    }

    fn parent(&self, cell: Cell) -> Option<Dir> {
        self.has_parent.contains(cell).then(|| {
            let i = cell.index();
            Dir::from_index(self.parents[i / 4] >> (2 * (i % 4)) & 3)
        })
    }

    fn set_parent(&mut self, cell: Cell, dir: Dir) {
        if cell == self.start || self.has_parent.contains(cell) {
            return;
        }
        let i = cell.index();
        let shift = 2 * (i % 4);
        self.parents[i / 4] = (self.parents[i / 4] & !(3 << shift)) | ((dir as u8) << shift);
        self.has_parent.insert(cell);
    }

    fn protected(&self, cell: Cell) -> bool {
        cell == self.start || self.is_goal(cell)
    }

    /// §3.5.3: at a dead end, mark it and the single-path corridor leading
    /// to it.
    fn mark_dead_end(&mut self) {
        let mut cell = self.pos;
        if self.protected(cell)
            || !self.maze.is_fully_known(cell)
            || self.maze.open_sides(cell) != 1
        {
            return;
        }
        let mut from: Option<Dir> = None;
        for _ in 0..MAX_CELLS {
            self.dead.insert(cell);
            let Some(dir) = Dir::ALL
                .into_iter()
                .find(|&d| Some(d) != from && self.maze.is_open(cell, d))
            else {
                return;
            };
            let Some(next) = self.maze.neighbour(cell, dir) else {
                return;
            };
            if self.protected(next)
                || self.dead.contains(next)
                || !self.maze.is_fully_known(next)
                || self.maze.open_sides(next) != 2
            {
                return;
            }
            from = Some(dir.opposite());
            cell = next;
        }
    }

    /// §3.5.4: when the current cell closes a loop with a cell visited
    /// before, and no cell of the loop has a way still unexplored and none is
    /// a goal cell, the loop's cells are marked dead.
    fn mark_closed_loop(&mut self) {
        let pos = self.pos;
        let Some(parent_dir) = self.parent(pos) else {
            return;
        };
        for dir in Dir::ALL {
            if dir == parent_dir || !self.maze.is_open(pos, dir) {
                continue;
            }
            let Some(other) = self.maze.neighbour(pos, dir) else {
                continue;
            };
            if !(self.has_parent.contains(other) || other == self.start) {
                continue;
            }
            // Both chains up to their common ancestor form the loop.
            let mut on_a = CellSet::new();
            let mut cell = pos;
            on_a.insert(cell);
            while let Some(up) = self.parent(cell).and_then(|d| self.maze.neighbour(cell, d)) {
                if on_a.contains(up) {
                    break;
                }
                on_a.insert(up);
                cell = up;
            }
            let mut loop_cells = CellSet::new();
            let mut cell = other;
            loop {
                loop_cells.insert(cell);
                if on_a.contains(cell) {
                    break;
                }
                match self.parent(cell).and_then(|d| self.maze.neighbour(cell, d)) {
                    Some(up) if !loop_cells.contains(up) => cell = up,
                    _ => return,
                }
            }
            let ancestor = cell;
            let mut cell = pos;
            while cell != ancestor {
                loop_cells.insert(cell);
                match self.parent(cell).and_then(|d| self.maze.neighbour(cell, d)) {
                    Some(up) => cell = up,
                    None => return,
                }
            }
            loop_cells.remove(ancestor);
            let useful = loop_cells.iter().any(|c| {
                self.is_goal(c)
                    || !self.maze.is_fully_known(c)
                    || self.unexplored_branch(c, Dir::North, &FRL).is_some()
            });
            if !useful && !loop_cells.iter().any(|c| self.protected(c)) {
                for c in loop_cells.iter() {
                    self.dead.insert(c);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brain(strategy: Strategy, x: u8, y: u8, heading: Dir) -> Brain {
        let mut goals = CellSet::new();
        goals.insert(Cell::new(7, 7));
        let config = SearchConfig {
            width: 16,
            height: 16,
            start: Cell::new(x, y),
            heading,
            goals,
            strategy,
        };
        Brain::new(&config).unwrap()
    }

    #[test]
    fn centripetal_fork_order_follows_the_quadrant_table() {
        use Rel::{Front as F, Left as L, Right as R};
        let cases = [
            // (x, y, heading, first three preferences), thesis §3.6 table.
            (12, 3, Dir::North, [F, L, R]),
            (12, 3, Dir::East, [L, F, R]),
            (12, 3, Dir::South, [R, F, L]),
            (12, 3, Dir::West, [F, R, L]),
            (12, 12, Dir::North, [L, F, R]),
            (12, 12, Dir::East, [R, F, L]),
            (12, 12, Dir::South, [F, R, L]),
            (12, 12, Dir::West, [F, L, R]),
            (3, 3, Dir::North, [F, R, L]),
            (3, 3, Dir::East, [F, L, R]),
            (3, 3, Dir::South, [L, F, R]),
            (3, 3, Dir::West, [R, F, L]),
            (3, 12, Dir::North, [R, F, L]),
            (3, 12, Dir::East, [F, R, L]),
            (3, 12, Dir::South, [F, L, R]),
            (3, 12, Dir::West, [L, F, R]),
        ];
        for (x, y, h, want) in cases {
            let order = brain(Strategy::FloodCentripetal, x, y, h).fork_order();
            assert_eq!(order[..3], want, "({x}, {y}) heading {h:?}");
            assert_eq!(order[3], Rel::Back);
        }
        // Every listed preference turns towards the centre first where it can.
        assert_eq!(
            brain(Strategy::Dfs, 12, 3, Dir::East).fork_order()[0],
            Rel::Front
        );
    }

    #[test]
    fn strategy_names_round_trip() {
        for s in Strategy::ALL {
            assert_eq!(Strategy::from_name(s.name()), Some(s));
        }
        assert_eq!(Strategy::from_name("astar"), None);
    }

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
        };
        assert_eq!(Brain::new(&c).err(), Some(ConfigError::NoGoal));
        c.start = Cell::new(16, 0);
        c.goals.insert(Cell::new(7, 7));
        assert_eq!(Brain::new(&c).err(), Some(ConfigError::StartOutside));
        c.width = 40;
        assert!(matches!(Brain::new(&c).err(), Some(ConfigError::Size(_))));
    }

    #[test]
    fn optimistic_flood_walks_straight_to_the_goal_of_an_open_maze() {
        let mut b = brain(Strategy::Optimal, 7, 0, Dir::North);
        for step in 0..7 {
            b.sense(Walls::default());
            assert_eq!(
                b.decide(),
                Decision::Go(Move {
                    turn: Rel::Front,
                    cells: 1
                }),
                "step {step}"
            );
        }
        assert_eq!(b.position(), Cell::new(7, 7));
    }

    /// A corridor north from (0, 0): walls left and right, open ahead.
    const CORRIDOR: Walls = Walls {
        left: true,
        front: false,
        right: true,
    };

    #[test]
    fn one_reading_against_the_map_is_resolved_by_the_later_one() {
        let mut b = brain(Strategy::FloodFrl, 0, 0, Dir::North);
        b.sense(CORRIDOR);
        assert_eq!(b.maze().side(Cell::new(0, 0), Dir::East), Side::Wall);
        // Back at (0, 0) the east side reads open this time.
        b.sense(Walls {
            right: false,
            ..CORRIDOR
        });
        assert_eq!(b.maze().side(Cell::new(0, 0), Dir::East), Side::Open);
        assert!(matches!(b.decide(), Decision::Go(_)));
    }

    #[test]
    fn readings_against_the_map_in_two_of_four_cells_mean_lost() {
        let mut b = brain(Strategy::FloodFrl, 0, 0, Dir::North);
        b.sense(CORRIDOR);
        // The outer wall on the left reads open: one conflict.
        b.sense(Walls {
            left: false,
            ..CORRIDOR
        });
        assert!(matches!(b.decide(), Decision::Go(_)));
        let at = b.position();
        b.sense(CORRIDOR);
        // Back in (0, 0) facing north again: its east wall now reads open.
        b.restart();
        b.sense(Walls {
            left: false,
            ..CORRIDOR
        });
        b.sense(Walls {
            right: false,
            ..CORRIDOR
        });
        assert_eq!(b.decide(), Decision::Finished(Outcome::Lost));
        // The cells read while lost are forgotten, the outer wall is kept.
        assert_eq!(b.maze().side(Cell::new(0, 0), Dir::East), Side::Unknown);
        assert_eq!(b.maze().side(Cell::new(0, 0), Dir::West), Side::Wall);
        // A touch puts it back at the start, and the search goes on.
        b.restart();
        assert_eq!((b.position(), b.heading()), (Cell::new(0, 0), Dir::North));
        b.sense(CORRIDOR);
        assert!(matches!(b.decide(), Decision::Go(_)));
        assert_ne!(at, Cell::new(0, 0));
    }

    #[test]
    fn depth_first_search_goes_on_from_the_start_after_a_touch() {
        let mut b = brain(Strategy::Dfs, 0, 0, Dir::North);
        // Six cells up a corridor.
        for _ in 0..6 {
            b.sense(CORRIDOR);
            assert!(matches!(b.decide(), Decision::Go(_)));
        }
        // Picked up and put back at the start: the last four cells read
        // are forgotten, (0, 1) is still known and has nothing new, and
        // the start has no parent to back-track to; the frontier beyond
        // is reached over known cells.
        b.restart();
        b.sense(CORRIDOR);
        assert_eq!(
            b.decide(),
            Decision::Go(Move {
                turn: Rel::Front,
                cells: 1
            })
        );
        assert_eq!(b.phase(), Phase::ToGoal);
    }
}
