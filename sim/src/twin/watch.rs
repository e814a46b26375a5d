//! The firmware's belief against the truth: at each decision, how far the
//! mouse is from the edge of the cell the firmware believes it is entering
//! (reported past 45 mm, printed with `--trace`), and whether each fast
//! run drove the cells its plan named.

use std::collections::VecDeque;

use firmware_core::{Brain, Cell, Dir, Firmware, MotionLimits, RouteKind, RunState, Side};

use super::logger::Events;
use super::report::TwinReport;
use crate::log::record::Event;
use crate::mazefile::MazeFile;
use crate::physics::world::{CELL_M, Pose, cell_pose};

/// Farthest the mouse may be from where the firmware believes it is when
/// it decides before the twin reports it mislocalised, m.
const LOST_M: f64 = 0.045;

/// What the watch remembers between physics steps.
pub(super) struct Watch {
    trace: bool,
    believed: (Cell, Dir),
    history: VecDeque<(Cell, Dir)>,
    last_state: RunState,
    /// The brain as it stood on the way to a fast run (a plan is made
    /// from a copy of it).
    before_fast: Option<Brain>,
    /// The fast run's planned cells and the cells driven so far.
    plan: Option<(Vec<Cell>, Driven)>,
    /// The cells each fast run drove, in order.
    pub driven: Vec<Driven>,
}

/// The cells a fast run drove, the start first, and when it entered them.
#[derive(Clone, Debug, Default)]
pub struct Driven {
    /// The cells, the start first.
    pub cells: Vec<Cell>,
    /// When the axle entered each cell after the start, s.
    pub entered_s: Vec<f64>,
}

/// The cells a fast run's plan drives, the start first, planned on a copy
/// of the brain as it stood before the run.
fn planned_cells(brain: &Brain, limits: &MotionLimits) -> Vec<Cell> {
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

impl Watch {
    /// The watch of a firmware at power-up; `trace` prints each decision.
    pub fn new(trace: bool, fw: &Firmware) -> Watch {
        Watch {
            trace,
            believed: (fw.brain().position(), fw.brain().heading()),
            history: VecDeque::new(),
            last_state: fw.state(),
            before_fast: None,
            plan: None,
            driven: Vec::new(),
        }
    }

    /// At a decision in the search or a fast run (the believed cell has
    /// changed): the mouse, at `p`, should be entering the cell the brain
    /// believed in one decision ago (two in a fast run, which plans a move
    /// ahead); a state's first decisions leave no such cell yet.
    /// A change of state starts afresh from the firmware's belief then.
    pub fn decisions(
        &mut self,
        fw: &Firmware,
        p: Pose,
        t: f64,
        file: &MazeFile,
        report: &mut TwinReport,
        events: &mut Events,
    ) {
        let now_believed = (fw.brain().position(), fw.brain().heading());
        if fw.state() != self.last_state {
            // A new state starts from what the firmware believes now: a
            // fast run has planned its first two moves at once, so the
            // cell before them is never one being entered.
            self.history.clear();
            self.believed = now_believed;
            return;
        }
        if !matches!(fw.state(), RunState::Search | RunState::FastRun)
            || now_believed == self.believed
        {
            return;
        }
        self.history.push_back(self.believed);
        self.believed = now_believed;
        let back = if fw.state() == RunState::FastRun {
            2
        } else {
            1
        };
        let entering =
            (self.history.len() >= back).then(|| self.history[self.history.len() - back]);
        if self.history.len() > 2 {
            self.history.pop_front();
        }
        let Some((cell, heading)) = entering else {
            return;
        };
        let edge = cell_pose(cell, heading).apply((-CELL_M / 2.0, 0.0));
        let off = ((p.x - edge.0).powi(2) + (p.y - edge.1).powi(2)).sqrt();
        if self.trace {
            trace(fw, p, t, file, (cell, heading), edge);
        }
        // Not a failure in itself: the firmware may notice and stop, or
        // find its way again.
        if off > LOST_M {
            report.mislocalised_s.get_or_insert(t);
            events.push(t, Event::Mislocalised(off * 1000.0));
        }
    }

    /// The fast-run plan against the cells driven, at changes of the run
    /// state: a plan on entering a fast run, the verdict on leaving it.
    pub fn state_changes(&mut self, fw: &Firmware, report: &mut TwinReport) {
        // The brain does not change while the mouse stops and turns at the
        // start: one copy on entering that state serves the next fast run.
        if fw.state() == RunState::Homing && self.last_state != RunState::Homing {
            self.before_fast = Some(fw.brain().clone());
        }
        if fw.state() == self.last_state {
            return;
        }
        if fw.state() == RunState::FastRun
            && let Some(before) = &self.before_fast
        {
            self.plan = Some((planned_cells(before, fw.limits()), Driven::default()));
        }
        if self.last_state == RunState::FastRun
            && let Some((want, got)) = self.plan.take()
        {
            if self.trace && want != got.cells {
                eprintln!("planned {want:?}\ndriven  {:?}", got.cells);
            }
            let followed = report.fast_path_followed.unwrap_or(true) && want == got.cells;
            report.fast_path_followed = Some(followed);
            self.driven.push(got);
        }
        self.last_state = fw.state();
    }

    /// The axle has entered `cell` at `t` (s): a fast run under way drove
    /// it.
    pub fn cell_entered(&mut self, cell: Option<Cell>, start: Cell, t: f64) {
        if let (Some((_, got)), Some(c)) = (&mut self.plan, cell) {
            if got.cells.is_empty() {
                got.cells.push(start);
            }
            got.cells.push(c);
            got.entered_s.push(t);
        }
    }

    /// The start key has been pressed and the main loop has run once:
    /// decisions are watched from what the firmware believes now.
    pub fn started(&mut self, fw: &Firmware) {
        self.believed = (fw.brain().position(), fw.brain().heading());
        self.last_state = fw.state();
    }

    /// The handler has pressed the start key (before the main loop runs):
    /// a fast run to come is planned from the brain at the start.
    pub fn touch_begun(&mut self, fw: &Firmware) {
        self.before_fast = Some(fw.brain().clone());
        self.last_state = fw.state();
    }

    /// The touch is over: decisions are watched afresh from the start.
    pub fn touch_ended(&mut self, fw: &Firmware) {
        self.history.clear();
        self.believed = (fw.brain().position(), fw.brain().heading());
        self.plan = None;
    }
}

/// Prints where the mouse is against the edge of the cell the firmware
/// believes it is entering, and the sides its map has wrong there.
fn trace(
    fw: &Firmware,
    p: Pose,
    t: f64,
    file: &MazeFile,
    (cell, heading): (Cell, Dir),
    edge: (f64, f64),
) {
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
