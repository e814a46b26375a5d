//! Every turn of every run, from the true pose: a turn is a cell the mouse
//! leaves in another direction than it entered (a 90° arc, or a 180° turn
//! at a dead end). At the cell's entry and exit edges: the axle's lateral
//! offset from the centre line and the heading error; inside the cell: the
//! chassis' smallest clearance to a wall or post, the peak lateral
//! acceleration (10 ms mean) over μ·g and the peak tyre slip.

use firmware_core::{Cell, Dir, Rel};
use serde::Serialize;

use crate::physics::world::{CELL_M, Pose};

/// One turn, measured.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct TurnReport {
    /// The run it was made in: "search" or "fast".
    pub run: &'static str,
    /// When the axle entered the turn's cell, s.
    pub t_s: f64,
    /// The turn's cell.
    pub cell: (u8, u8),
    /// "left", "right" or "about" (180°).
    pub turn: &'static str,
    /// At the entry edge: the axle's offset from the centre line of the
    /// way in, mm (positive to the left).
    pub entry_offset_mm: f64,
    /// At the entry edge: heading less the way in, degrees (positive left).
    pub entry_heading_deg: f64,
    /// At the exit edge: the offset from the centre line of the way out, mm.
    pub exit_offset_mm: f64,
    /// At the exit edge: heading less the way out, degrees.
    pub exit_heading_deg: f64,
    /// The chassis' smallest distance to a wall or post in the cell, mm.
    pub clearance_mm: f64,
    /// Peak lateral acceleration (10 ms mean) over μ·g in the cell.
    pub peak_lateral_mu_g: f64,
    /// Peak tyre slip speed in the cell, m/s.
    pub peak_slip_m_s: f64,
}

/// A turn as one line of text (the logs' `turn:` events).
pub fn line(t: &TurnReport) -> String {
    format!(
        "{} t={:.2} s ({}, {}) {}: in {:+.1} mm {:+.1}°, out {:+.1} mm {:+.1}°, clearance {:.1} mm, {:.3} μ·g, slip {:.3} m/s",
        t.run,
        t.t_s,
        t.cell.0,
        t.cell.1,
        t.turn,
        t.entry_offset_mm,
        t.entry_heading_deg,
        t.exit_offset_mm,
        t.exit_heading_deg,
        t.clearance_mm,
        t.peak_lateral_mu_g,
        t.peak_slip_m_s
    )
}

/// The cell the axle is in, since its entry edge.
struct Visit {
    run: &'static str,
    cell: Cell,
    way_in: Dir,
    t_s: f64,
    entry: (f64, f64),
    clearance_m: f64,
    lateral: f64,
    slip: f64,
}

/// The turns so far and the cell under way.
#[derive(Default)]
pub(super) struct Turns {
    visit: Option<Visit>,
    /// The turns measured, in order.
    pub done: Vec<TurnReport>,
}

/// The heading of `dir`, rad (east 0, north π/2).
fn angle(dir: Dir) -> f64 {
    match dir {
        Dir::East => 0.0,
        Dir::North => std::f64::consts::FRAC_PI_2,
        Dir::West => std::f64::consts::PI,
        Dir::South => -std::f64::consts::FRAC_PI_2,
    }
}

/// The axle's offset from the centre line through `cell` along `dir`
/// (mm, positive to the left) and its heading error (degrees).
fn off_line(p: Pose, cell: Cell, dir: Dir) -> (f64, f64) {
    let (cx, cy) = (
        (cell.x as f64 + 0.5) * CELL_M,
        (cell.y as f64 + 0.5) * CELL_M,
    );
    let a = angle(dir);
    let offset = -(p.x - cx) * a.sin() + (p.y - cy) * a.cos();
    let error = (p.heading - a).sin().atan2((p.heading - a).cos());
    (offset * 1000.0, error.to_degrees())
}

/// The side of `from` that leads to its neighbour `to`, if they are
/// neighbours.
fn way(from: Cell, to: Cell) -> Option<Dir> {
    let (dx, dy) = (to.x as i32 - from.x as i32, to.y as i32 - from.y as i32);
    match (dx, dy) {
        (0, 1) => Some(Dir::North),
        (1, 0) => Some(Dir::East),
        (0, -1) => Some(Dir::South),
        (-1, 0) => Some(Dir::West),
        _ => None,
    }
}

impl Turns {
    /// One physics step inside the current cell.
    pub fn step(&mut self, clearance_m: Option<f64>, lateral: f64, slip: f64) {
        if let Some(v) = &mut self.visit {
            v.clearance_m = v.clearance_m.min(clearance_m.unwrap_or(f64::INFINITY));
            v.lateral = v.lateral.max(lateral);
            v.slip = v.slip.max(slip);
        }
    }

    /// The axle has crossed from `from` into `to` at `t_s`, pose `p`, in
    /// run `run` (None between runs): a turn ends if the way out is not
    /// the way in, and a new cell begins.
    pub fn crossed(
        &mut self,
        from: Option<Cell>,
        to: Option<Cell>,
        p: Pose,
        t_s: f64,
        run: Option<&'static str>,
    ) {
        let way_out = from.zip(to).and_then(|(f, t)| way(f, t));
        if let (Some(v), Some(out), Some(to)) = (self.visit.take(), way_out, to)
            && Some(v.cell) == from
            && out != v.way_in
        {
            let turn = match v.way_in.rel_to(out) {
                Rel::Left => "left",
                Rel::Right => "right",
                _ => "about",
            };
            let exit = off_line(p, to, out);
            self.done.push(TurnReport {
                run: v.run,
                t_s: v.t_s,
                cell: (v.cell.x, v.cell.y),
                turn,
                entry_offset_mm: v.entry.0,
                entry_heading_deg: v.entry.1,
                exit_offset_mm: exit.0,
                exit_heading_deg: exit.1,
                clearance_mm: v.clearance_m * 1000.0,
                peak_lateral_mu_g: v.lateral,
                peak_slip_m_s: v.slip,
            });
        }
        self.visit = match (run, to, way_out) {
            (Some(run), Some(cell), Some(way_in)) => Some(Visit {
                run,
                cell,
                way_in,
                t_s,
                entry: off_line(p, cell, way_in),
                clearance_m: f64::INFINITY,
                lateral: 0.0,
                slip: 0.0,
            }),
            _ => None,
        };
    }

    /// The handler picked the mouse up: the cell under way is no turn.
    pub fn touched(&mut self) {
        self.visit = None;
    }
}

/// A fast-run turn entered with more heading error than this is counted
/// off its line, degrees: it turns the path after it by that much.
pub const OFF_HEADING_DEG: f64 = 3.0;

/// A fast-run turn entered farther than this from its centre line is
/// counted off its line, mm: an arc begun that far aside ends that far
/// late, and the firmware's position fixes move a cell edge by at most
/// this much.
pub const OFF_OFFSET_MM: f64 = 15.0;

/// A fast-run turn that comes closer than this to a wall or post is
/// counted tight, mm: under a third of the 33–38 mm the classic batch's
/// turns on their line leave.
pub const TIGHT_MM: f64 = 10.0;

/// How many fast-run turns were entered off their line, or came close to
/// the walls: the spread under the worst turn, which one crash or none
/// hides.
#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct FastTurns {
    /// Fast-run turns measured.
    pub count: usize,
    /// Entered more than [`OFF_HEADING_DEG`] off the way in.
    pub heading_off: usize,
    /// Entered more than [`OFF_OFFSET_MM`] beside the centre line.
    pub offset_off: usize,
    /// Closer than [`TIGHT_MM`] to a wall or post.
    pub tight: usize,
}

impl FastTurns {
    /// The counts over `turns`' fast-run turns.
    pub fn of(turns: &[TurnReport]) -> FastTurns {
        let count =
            |f: fn(&TurnReport) -> bool| turns.iter().filter(|t| t.run == "fast" && f(t)).count();
        FastTurns {
            count: count(|_| true),
            heading_off: count(|t| t.entry_heading_deg.abs() > OFF_HEADING_DEG),
            offset_off: count(|t| t.entry_offset_mm.abs() > OFF_OFFSET_MM),
            tight: count(|t| t.clearance_mm < TIGHT_MM),
        }
    }
}

impl std::ops::Add for FastTurns {
    type Output = FastTurns;

    /// The counts of both.
    fn add(self, o: FastTurns) -> FastTurns {
        FastTurns {
            count: self.count + o.count,
            heading_off: self.heading_off + o.heading_off,
            offset_off: self.offset_off + o.offset_off,
            tight: self.tight + o.tight,
        }
    }
}

/// A batch's view of a run's turns: how many, and the worst of each kind.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct TurnSummary {
    /// Turns measured.
    pub count: usize,
    /// The fast-run turns off their line or tight.
    pub fast: FastTurns,
    /// The turn with the smallest clearance.
    pub tightest: Option<TurnReport>,
    /// The turn with the largest exit offset (either side).
    pub widest_exit: Option<TurnReport>,
    /// The turn with the largest peak lateral acceleration.
    pub hardest: Option<TurnReport>,
}

impl TurnSummary {
    /// The summary of `turns`.
    pub fn of(turns: &[TurnReport]) -> TurnSummary {
        let worst = |key: fn(&TurnReport) -> f64| {
            turns
                .iter()
                .max_by(|a, b| key(a).total_cmp(&key(b)))
                .cloned()
        };
        TurnSummary {
            count: turns.len(),
            fast: FastTurns::of(turns),
            tightest: worst(|t| -t.clearance_mm),
            widest_exit: worst(|t| t.exit_offset_mm.abs()),
            hardest: worst(|t| t.peak_lateral_mu_g),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_arc_through_a_cell_is_one_turn_measured_at_its_edges() {
        let mut turns = Turns::default();
        let (a, b, c) = (Cell::new(0, 0), Cell::new(0, 1), Cell::new(1, 1));
        // Into (0, 1) heading north, 2 mm right of its centre line, 1° left.
        let entry = Pose {
            x: 0.5 * CELL_M + 0.002,
            y: CELL_M,
            heading: (90.0f64 + 1.0).to_radians(),
        };
        turns.crossed(Some(a), Some(b), entry, 1.0, Some("search"));
        turns.step(Some(0.030), 0.2, 0.01);
        turns.step(Some(0.025), 0.1, 0.02);
        // Out east into (1, 1), 3 mm left of the centre line (north of it).
        let exit = Pose {
            x: CELL_M,
            y: 1.5 * CELL_M + 0.003,
            heading: (-2.0f64).to_radians(),
        };
        turns.crossed(Some(b), Some(c), exit, 1.6, Some("search"));
        let [t] = &turns.done[..] else {
            panic!("{:?}", turns.done)
        };
        assert_eq!((t.run, t.cell, t.turn), ("search", (0, 1), "right"));
        assert!(
            (t.entry_offset_mm + 2.0).abs() < 1e-9,
            "{}",
            t.entry_offset_mm
        );
        assert!((t.entry_heading_deg - 1.0).abs() < 1e-9);
        assert!(
            (t.exit_offset_mm - 3.0).abs() < 1e-9,
            "{}",
            t.exit_offset_mm
        );
        assert!((t.exit_heading_deg + 2.0).abs() < 1e-9);
        assert!((t.clearance_mm - 25.0).abs() < 1e-9);
        assert_eq!((t.peak_lateral_mu_g, t.peak_slip_m_s), (0.2, 0.02));
        // Straight on from (1, 1) east: no turn.
        turns.crossed(Some(c), Some(Cell::new(2, 1)), exit, 2.0, Some("search"));
        assert_eq!(turns.done.len(), 1);
    }

    #[test]
    fn fast_turns_count_the_fast_runs_turns_entered_off_their_line_or_tight() {
        let turn = |run, heading: f64, offset: f64, clearance| TurnReport {
            run,
            t_s: 0.0,
            cell: (0, 0),
            turn: "left",
            entry_offset_mm: offset,
            entry_heading_deg: heading,
            exit_offset_mm: 0.0,
            exit_heading_deg: 0.0,
            clearance_mm: clearance,
            peak_lateral_mu_g: 0.0,
            peak_slip_m_s: 0.0,
        };
        let turns = [
            // On its line, and at each limit: not counted.
            turn("fast", 0.5, 2.0, 30.0),
            turn("fast", -OFF_HEADING_DEG, OFF_OFFSET_MM, TIGHT_MM),
            // Past them, either way.
            turn("fast", -3.5, 1.0, 30.0),
            turn("fast", 1.0, -16.0, 9.0),
            // A search turn counts for none of them.
            turn("search", 9.0, 40.0, 1.0),
        ];
        let f = FastTurns::of(&turns);
        assert_eq!(
            (f.count, f.heading_off, f.offset_off, f.tight),
            (4, 1, 1, 1)
        );
        assert_eq!((f + f).heading_off, 2);
    }
}
