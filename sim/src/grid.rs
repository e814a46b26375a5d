//! The grid twin: the unchanged firmware brain on a discrete maze with
//! perfect sensing of the walls of the cell the mouse is in (as the mms
//! simulator does), then a fast run on the plan the brain makes.

use firmware_core::{
    Brain, Cell, CellSet, Decision, Dir, MotionLimits, Move, Outcome, Rel, RouteKind, Side,
    StepMap, Strategy, UNREACHABLE, Unknown, Walls,
};

use crate::log::record::{Event, Frame, Recorder, RunInfo};
use crate::mazefile::MazeFile;
use crate::scene::Loaded;

/// Why a grid run could not be made.
#[derive(Debug, thiserror::Error)]
pub enum GridError {
    /// The maze file has walls nobody knows; the twin needs the real maze.
    #[error("{maze}: {count} cells have unknown walls; the twin needs a fully known maze")]
    Unknown {
        /// The maze.
        maze: String,
        /// Cells with an unknown side.
        count: usize,
    },
    /// The brain refused the maze (size, start or goal).
    #[error("{maze}: the firmware cannot use this maze: {reason:?}")]
    Config {
        /// The maze.
        maze: String,
        /// What the firmware said.
        reason: firmware_core::ConfigError,
    },
    /// The brain drove into a wall it should have seen.
    #[error("{maze}: the mouse drove into the {dir:?} wall of ({}, {})", cell.x, cell.y)]
    Crash {
        /// The maze.
        maze: String,
        /// Where.
        cell: Cell,
        /// Which side.
        dir: Dir,
    },
    /// The brain kept moving past any sensible search length.
    #[error("{maze}: the search did not end within {moves} moves")]
    NoEnd {
        /// The maze.
        maze: String,
        /// The move limit reached.
        moves: u32,
    },
}

/// Length, turns and effective distance of one path.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PathStats {
    /// Cells driven.
    pub cells: u32,
    /// 90° turns (a 180° turn counts 2).
    pub turns: u32,
    /// mms effective distance: cells past the second of one straight count ½.
    pub effective: f64,
    /// Time under the motion limits' cost model, s.
    pub time_s: f64,
    /// The cells in order, the start first.
    #[serde(skip)]
    pub path: Vec<Cell>,
}

/// Everything one grid run measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct GridReport {
    /// The maze.
    pub maze: String,
    /// The strategy's name.
    pub algorithm: &'static str,
    /// How the search ended.
    #[serde(serialize_with = "outcome_name")]
    pub outcome: Outcome,
    /// Cells walked from the start to the goal (thesis table 3.5).
    pub cells_to_goal: Option<u32>,
    /// Cells walked in the whole search, until back at the start.
    pub search_cells: u32,
    /// 90° turns in the whole search (table 3.7 counts turns of the search).
    pub search_turns: u32,
    /// The fewest-cell fast-run path on the brain's final map (table 3.6).
    pub fewest: Option<PathStats>,
    /// The least-time fast-run path, the one the fast run drives.
    pub timed: Option<PathStats>,
    /// The true shortest path in cells (breadth-first on the real maze).
    pub true_shortest: Option<u32>,
    /// Whether the fewest-cell path found is a true shortest path.
    pub is_shortest: bool,
    /// mms score: best run turns + best run effective distance +
    /// 0.1 × (total turns + total effective distance); 2000 without a goal.
    pub score: f64,
    /// The cells of the search, in order.
    #[serde(skip)]
    pub trajectory: Vec<Cell>,
}

fn outcome_name<S: serde::Serializer>(o: &Outcome, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(o.name())
}

/// Effective distance of a straight of `cells` cells (mms rule).
pub fn effective(cells: u32) -> f64 {
    if cells <= 2 {
        cells as f64
    } else {
        2.0 + (cells - 2) as f64 / 2.0
    }
}

/// The walls the sensors see from `cell` facing `heading` in the real maze.
pub fn sense(file: &MazeFile, cell: Cell, heading: Dir) -> Walls {
    let wall = |rel: Rel| file.maze.side(cell, heading.turn(rel)) != Side::Open;
    Walls {
        left: wall(Rel::Left),
        front: wall(Rel::Front),
        right: wall(Rel::Right),
    }
}

/// The true shortest start–goal path in cells, if the goal is reachable.
pub fn true_shortest(file: &MazeFile) -> Option<u32> {
    let mut map = StepMap::new();
    map.flood(&file.maze, &file.goals, Unknown::Wall, &CellSet::new());
    Some(map.get(file.start))
        .filter(|&s| s != UNREACHABLE)
        .map(u32::from)
}

/// What the grid twin gives the brain, as the firmware of a robot and
/// scene has it: the fast run's motion limits and the search's trip cap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The motion limits of the time-cost plan (the robot's fast run).
    pub limits: MotionLimits,
    /// Most start-to-goal trips of the search.
    pub trips: u8,
}

impl Settings {
    /// The settings of a scene's robot and competition.
    pub fn of(loaded: &Loaded) -> Settings {
        Settings {
            limits: crate::firmware_config(loaded).fast_limits(),
            trips: loaded.scene.search_runs,
        }
    }

    /// The settings of the built-in scene (the thesis robot, four trips).
    pub fn builtin() -> Settings {
        Settings::of(&crate::scene::builtin())
    }
}

/// Runs the search and the fast run of `strategy` on a maze.
pub fn run(
    file: &MazeFile,
    strategy: Strategy,
    settings: &Settings,
) -> Result<GridReport, GridError> {
    run_logged(file, strategy, settings, &mut [])
}

/// The grid twin's log: a frame at every cell the mouse stops in, on the
/// clock of the motion limits' cost model (each move takes what the plan
/// says it takes), with the walls of the cell as the five sensors see
/// them.
struct GridLog<'r, 'a> {
    recorders: &'r mut [&'a mut dyn Recorder],
    t_s: f64,
    walls: Option<firmware_core::Maze>,
    steps: Option<StepMap>,
}

impl GridLog<'_, '_> {
    fn begin(&mut self, file: &MazeFile) {
        if self.recorders.is_empty() {
            return;
        }
        let robot = crate::scene::builtin().robot;
        let info = RunInfo::new(
            "grid twin".into(),
            "(none: the grid twin; the outline is the default robot's)".into(),
            0,
            file,
            &robot,
        );
        for r in self.recorders.iter_mut() {
            r.begin(&info);
        }
    }

    /// A move that took `us` microseconds ended at `pos`, facing `heading`.
    fn at(&mut self, us: u64, file: &MazeFile, brain: &Brain, pos: Cell, heading: Dir) {
        self.t_s += us as f64 / 1e6;
        if self.recorders.is_empty() {
            return;
        }
        let pose = crate::physics::world::cell_pose(pos, heading);
        let half = (crate::physics::world::CELL_M - crate::physics::world::WALL_M) / 2.0;
        let mut ir = [crate::physics::ir::Reading::default(); 5];
        let rels = [
            Some(Rel::Left),
            None,
            Some(Rel::Front),
            None,
            Some(Rel::Right),
        ];
        for (k, (r, rel)) in ir.iter_mut().zip(rels).enumerate() {
            let angle = pose.heading + std::f64::consts::FRAC_PI_4 * (2.0 - k as f64);
            let wall = rel.is_some_and(|rel| file.maze.side(pos, heading.turn(rel)) != Side::Open);
            *r = crate::physics::ir::Reading {
                from: (pose.x, pose.y),
                angle,
                hit: wall.then_some(half),
                range: half,
                setting: 0,
                code: wall as u8,
            };
        }
        let frame = Frame {
            t_s: self.t_s,
            pose,
            believed: crate::physics::world::cell_pose(brain.position(), brain.heading()),
            wheels: Default::default(),
            lateral_mu_g: 0.0,
            raw_mu_g: (0.0, 0.0),
            forward_mu_g: 0.0,
            ir,
        };
        let walls_changed = self.walls.as_ref() != Some(brain.maze());
        let steps_changed = self.steps.as_ref() != Some(brain.step_map());
        for r in self.recorders.iter_mut() {
            r.frame(&frame);
            if walls_changed {
                r.walls(self.t_s, brain.maze());
            }
            if steps_changed {
                r.steps(self.t_s, brain.maze(), brain.step_map());
            }
        }
        if walls_changed {
            self.walls = Some(brain.maze().clone());
        }
        if steps_changed {
            self.steps = Some(brain.step_map().clone());
        }
    }

    fn event(&mut self, event: Event) {
        for r in self.recorders.iter_mut() {
            r.event(self.t_s, &event);
        }
    }
}

/// [`run`], recording the search and the fast run to `recorders`: a frame
/// at every cell the mouse stops in, on the clock of the motion limits'
/// cost model, with the walls of the cell as the sensors see them. The
/// recorders are begun here and finished by the caller.
///
/// As the firmware does: the search stops at the trip cap, and at its end
/// the mouse turns in the start cell to face out (that turn counts in the
/// search) before the fast run is planned.
pub fn run_logged(
    file: &MazeFile,
    strategy: Strategy,
    settings: &Settings,
    recorders: &mut [&mut dyn Recorder],
) -> Result<GridReport, GridError> {
    let name = file.name.clone();
    let unknown = file
        .maze
        .cells()
        .filter(|&c| !file.maze.is_fully_known(c))
        .count();
    if unknown > 0 {
        return Err(GridError::Unknown {
            maze: name,
            count: unknown,
        });
    }
    let mut brain =
        Brain::new(&file.search_config(strategy, settings.trips)).map_err(|reason| {
            GridError::Config {
                maze: name.clone(),
                reason,
            }
        })?;
    let mut log = GridLog {
        recorders,
        t_s: 0.0,
        walls: None,
        steps: None,
    };
    log.begin(file);
    let mut s = search(file, &mut brain, &settings.limits, &mut log)?;
    if s.pos == file.start {
        let out = s.heading.rel_to(file.start_heading());
        brain.turn_in_place(out);
        s.heading = file.start_heading();
        s.turns += out.quarter_turns();
    }
    let (fewest, timed) = if s.outcome == Outcome::Solved {
        fast_runs(
            file,
            &mut brain,
            &settings.limits,
            (s.pos, s.heading),
            &mut log,
        )?
    } else {
        (None, None)
    };
    log.event(Event::End(
        (s.outcome != Outcome::Solved).then(|| format!("the search ended: {}", s.outcome.name())),
    ));
    let true_shortest = true_shortest(file);
    let is_shortest = matches!((&fewest, true_shortest), (Some(f), Some(t)) if f.cells == t);
    let fast_run = timed.as_ref().map(|t| (t.turns, t.effective));
    Ok(GridReport {
        maze: name,
        algorithm: strategy.name(),
        outcome: s.outcome,
        cells_to_goal: brain.cells_to_goal(),
        search_cells: s.cells,
        search_turns: s.turns,
        score: mms_score(s.to_goal, (s.turns, s.cells as f64), fast_run),
        fewest,
        timed,
        true_shortest,
        is_shortest,
        trajectory: s.trajectory,
    })
}

/// The fast-run plans from `at` once the search solved the maze: the
/// fewest-cell one (planned on a copy of the brain, not logged) and the
/// least-time one the fast run drives (logged).
fn fast_runs(
    file: &MazeFile,
    brain: &mut Brain,
    limits: &MotionLimits,
    at: (Cell, Dir),
    log: &mut GridLog,
) -> Result<(Option<PathStats>, Option<PathStats>), GridError> {
    let mut probe = brain.clone();
    let mut quiet = GridLog {
        recorders: &mut [],
        t_s: 0.0,
        walls: None,
        steps: None,
    };
    let fewest = follow(
        &mut probe,
        file,
        RouteKind::FewestCells,
        limits,
        at,
        &mut quiet,
    )?;
    log.event(Event::RunStart("fast"));
    let start_s = log.t_s;
    let timed = follow(brain, file, RouteKind::LeastTime, limits, at, log)?;
    if timed.is_some() {
        log.event(Event::Goal("fast", log.t_s - start_s));
    }
    Ok((fewest, timed))
}

/// Where a grid search ended and what it counted.
struct Search {
    outcome: Outcome,
    pos: Cell,
    heading: Dir,
    turns: u32,
    cells: u32,
    /// Turns and effective distance from the start to the goal, if reached.
    to_goal: Option<(u32, f64)>,
    trajectory: Vec<Cell>,
}

/// The search: the brain senses the true walls of each cell it enters and
/// decides, until it is done.
fn search(
    file: &MazeFile,
    brain: &mut Brain,
    limits: &MotionLimits,
    log: &mut GridLog,
) -> Result<Search, GridError> {
    let (mut pos, mut heading) = (file.start, file.start_heading());
    log.event(Event::RunStart("search"));
    log.at(0, file, brain, pos, heading);
    let mut trajectory = vec![pos];
    let (mut turns, mut cells) = (0u32, 0u32);
    let mut to_goal: Option<(u32, f64)> = None;
    let limit = 64 * (file.maze.width() * file.maze.height()) as u32;
    let outcome = loop {
        if cells > limit {
            return Err(GridError::NoEnd {
                maze: file.name.clone(),
                moves: limit,
            });
        }
        brain.sense(sense(file, pos, heading));
        match brain.decide() {
            Decision::Finished(outcome) => break outcome,
            Decision::Go(mv) => {
                (pos, heading) = drive(file, pos, heading, mv)?;
                turns += mv.turn.quarter_turns();
                cells += mv.cells as u32;
                trajectory.push(pos);
                let us = limits.straight_us(mv.cells as u32)
                    + mv.turn.quarter_turns() as u64 * limits.turn_us();
                log.at(us, file, brain, pos, heading);
                if to_goal.is_none() && file.goals.contains(pos) {
                    to_goal = Some((turns, cells as f64));
                    log.event(Event::Goal("search", log.t_s));
                }
            }
        }
    };
    Ok(Search {
        outcome,
        pos,
        heading,
        turns,
        cells,
        to_goal,
        trajectory,
    })
}

/// The mms score: the best run's turns and effective distance, plus a
/// tenth of all turns and distance; 2000 when the goal was never reached.
fn mms_score(to_goal: Option<(u32, f64)>, search: (u32, f64), fast: Option<(u32, f64)>) -> f64 {
    let Some(to_goal) = to_goal else {
        return 2000.0;
    };
    let best = [Some(to_goal), fast]
        .iter()
        .flatten()
        .map(|(t, e)| *t as f64 + e)
        .fold(f64::INFINITY, f64::min);
    let (ft, fe) = fast.unwrap_or((0, 0.0));
    best + 0.1 * ((search.0 + ft) as f64 + search.1 + fe)
}

fn drive(file: &MazeFile, mut pos: Cell, heading: Dir, mv: Move) -> Result<(Cell, Dir), GridError> {
    let dir = heading.turn(mv.turn);
    for _ in 0..mv.cells {
        match file.maze.neighbour(pos, dir) {
            Some(next) if file.maze.is_open(pos, dir) => pos = next,
            _ => {
                return Err(GridError::Crash {
                    maze: file.name.clone(),
                    cell: pos,
                    dir,
                });
            }
        }
    }
    Ok((pos, dir))
}

/// Plans and drives a fast run from `pos`; None when no known path exists.
fn follow(
    brain: &mut Brain,
    file: &MazeFile,
    kind: RouteKind,
    limits: &MotionLimits,
    (mut pos, mut heading): (Cell, Dir),
    log: &mut GridLog,
) -> Result<Option<PathStats>, GridError> {
    if brain.plan_fast_run(kind, limits).is_none() {
        return Ok(None);
    }
    let mut stats = PathStats {
        cells: 0,
        turns: 0,
        effective: 0.0,
        time_s: 0.0,
        path: vec![pos],
    };
    let mut us = 0u64;
    let limit = (file.maze.width() * file.maze.height()) as u32;
    while let Some(mv) = brain.next_fast_move(kind, limits) {
        let dir = heading.turn(mv.turn);
        (pos, heading) = drive(file, pos, heading, mv)?;
        let mut c = stats.path[stats.path.len() - 1];
        for _ in 0..mv.cells {
            c = file.maze.neighbour(c, dir).expect("driven above");
            stats.path.push(c);
        }
        stats.cells += mv.cells as u32;
        stats.turns += mv.turn.quarter_turns();
        stats.effective += effective(mv.cells as u32);
        let move_us =
            limits.straight_us(mv.cells as u32) + mv.turn.quarter_turns() as u64 * limits.turn_us();
        us += move_us;
        log.at(move_us, file, brain, pos, heading);
        if stats.cells > limit {
            return Err(GridError::NoEnd {
                maze: file.name.clone(),
                moves: limit,
            });
        }
    }
    debug_assert!(file.goals.contains(pos));
    stats.time_s = us as f64 / 1e6;
    Ok(Some(stats))
}
