//! Moves into motor legs: a straight of whole cells, a continuous 90° arc
//! with its lead-in and lead-out straights, a stop on the front wall, a
//! pivot, the shortest brake; the rounding of steps carried from one
//! straight to the next.

use super::Firmware;
use crate::brain::Move;
use crate::maze::Rel;
use crate::motion::arc::{TurnLegs, quarter_circle};
use crate::motion::motor::{Leg, Profile};
use crate::motion::queue::{Segment, Straight};

/// Steps of a stop's approach kept in hand for the front wall's near
/// level to be read and confirmed (its 0.8 ms latency and three periods
/// of 1.2 ms, 3 steps at 700 steps/s) before the stop's brake begins.
const STOP_MARGIN: u32 = 8;

/// How a move's last straight ends.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum End {
    /// At cruise speed (search, way home).
    Cruise,
    /// At turn speed: a turn follows (fast run).
    Turn,
    /// At rest at the centre of the move's last cell.
    Stop,
}

/// Where the queued motion ends.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Place {
    /// Crossing a cell's entry edge, at speed.
    Edge,
    /// At rest at a cell centre.
    Centre,
}

impl Firmware<'_> {
    pub(super) fn cruise(&self) -> (u16, u16) {
        if self.fast_table {
            (self.idx.fast_top, self.idx.fast_turn)
        } else {
            (self.idx.search, self.idx.search_turn)
        }
    }

    /// The table index of a turn's speed, the turn with `before` cells of
    /// straight before it and `after` after it: in fast runs a
    /// staircase's turn (no full cell of straight on one side) is slower,
    /// and in the search a turn straight after a turn (`before` 0).
    fn turn_speed(&self, before: u8, after: u8) -> u16 {
        if self.fast_table && before.min(after) <= 1 {
            self.idx.fast_stair_turn
        } else if self.search_staircase(before) {
            let speed = self.cfg.stair_turn_speed();
            self.tables.search.index_for(self.cfg.timer_hz, speed)
        } else {
            self.cruise().1
        }
    }

    /// The top speed (table index) of a straight of `um` entered at index
    /// `entry` and ending at index `end`: the run's cruise speed, and in
    /// fast runs faster, up to the sprint speed, as far as the straight
    /// still cruises a cell at the speed it reaches (one index a step up
    /// from `entry` and down to `end`). The posture corrects only while
    /// cruising: a straight that ramped up to 1400 steps/s and straight
    /// down again carried its heading error uncorrected into the turn
    /// after it (docs/physics.md, "Sprints"). With corrections on the
    /// ramp (`fast_ramp_corrections`) no cruise is kept: the straight
    /// sprints as far as it can ramp up and down again.
    fn straight_top(&self, um: u64, entry: u16, end: u16) -> u16 {
        let (top, _) = self.cruise();
        if !self.fast_table {
            return top;
        }
        let steps = self.steps(um) as i64;
        let cruise = if self.cfg.fast_ramp_corrections {
            0
        } else {
            self.steps(self.cfg.cell_mm as u64 * 1000) as i64
        };
        let fits = (steps - cruise + entry as i64 + end as i64) / 2;
        top.max(fits.clamp(0, self.idx.fast_sprint as i64) as u16)
    }

    /// Whether the search's next turn, with `before` cells of straight
    /// before it, is a staircase's (it comes right after a turn).
    fn search_staircase(&self, before: u8) -> bool {
        !self.fast_table && before == 0
    }

    /// The turn calibration (inset, lag) of the current run's turn speed,
    /// µm (a negative inset widens the arc).
    fn turn_calibration(&self) -> (i64, u64) {
        if self.fast_table {
            (
                self.cfg.fast_turn_inset_um as i64,
                self.cfg.fast_turn_lag_um as u64,
            )
        } else {
            (self.cfg.turn_inset_um as i64, self.cfg.turn_lag_um as u64)
        }
    }

    /// Whether the current run's continuous turns are clothoids.
    fn clothoid_turns(&self) -> bool {
        if self.fast_table {
            self.cfg.fast_clothoid_turns
        } else {
            self.cfg.search_clothoid_turns
        }
    }

    /// Whether 90° turns of the current run are continuous (else in place).
    pub(super) fn continuous_turns(&self) -> bool {
        if self.fast_table {
            self.cfg.fast_continuous_turns
        } else {
            self.cfg.search_continuous_turns
        }
    }

    /// Steps for `um` of straight, carrying the rounding to the next one.
    pub(super) fn straight_steps(&mut self, um: u64) -> u32 {
        let exact = um as i64 * 1000 + self.residual_nm as i64;
        let step = self.cfg.step_nm as i64;
        let steps = ((exact + step / 2) / step).max(0);
        // Within half a step either side: an i32 holds it.
        self.residual_nm = (exact - steps * step) as i32;
        steps as u32
    }

    pub(super) fn steps(&self, um: u64) -> u32 {
        ((um * 1000 + self.cfg.step_nm as u64 / 2) / self.cfg.step_nm as u64) as u32
    }

    /// Queues the segments of one move from the current place.
    pub(super) fn queue_move(&mut self, mv: Move, end: End) {
        let cell = self.cfg.cell_mm as u64 * 1000;
        let cells = mv.cells.max(1) as u64;
        // The table index the move's last straight starts at (from rest
        // at a centre; a straight on from an edge is taken as from rest,
        // the slower sprint).
        let mut entry = 0;
        let mut straight_um = match (mv.turn, self.place) {
            (Rel::Front, Place::Edge) => cells * cell,
            (Rel::Left | Rel::Right, Place::Edge) if self.continuous_turns() => {
                // A short straight, the arc, and the same straight out: on
                // the straights the walls can fix the position.
                let speed = self.turn_speed(self.last_cells, mv.cells);
                entry = speed;
                let (inset, lag) = self.turn_calibration();
                let cfg = if self.search_staircase(self.last_cells) {
                    self.cfg.stair_turns()
                } else {
                    self.cfg
                };
                // The arc's radius is drawn in by the inset; clothoids
                // shorten the straights beside it.
                let arc = cfg
                    .turn_geometry(inset, self.clothoid_turns(), self.fast_table)
                    .arc(self.table(), speed, self.turn_table(), mv.turn);
                let lead = cfg
                    .turn_straight(self.fast_table)
                    .saturating_add_signed(-(arc.shorten_um as i64));
                if lead > 0 {
                    let kind = if self.read_walls().front {
                        Straight::LeadIn
                    } else {
                        Straight::Plain
                    };
                    self.queue_straight(lead, speed, speed, kind);
                }
                self.queue_arc(arc);
                // The straight after it makes up the inset and the
                // calibrated lag.
                ((cells - 1) * cell + lead + lag).saturating_add_signed(inset)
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
            let (top, _) = self.cruise();
            let last = match (end, self.next_move) {
                (End::Cruise, _) => top,
                (End::Turn, next) => self.turn_speed(mv.cells, next.map_or(0, |n| n.cells)),
                (End::Stop, _) => 0,
            };
            let kind = if end == End::Stop {
                Straight::Stop
            } else {
                Straight::ToEdge
            };
            // A search clothoid's straight out of its cell keeps the
            // turn's speed: the next cell may turn again (a staircase),
            // and sped up between the arcs and braked again on the next
            // lead-in, the mouse came out of staircases 3-4° off at
            // 650 steps/s. (`entry` is set by a continuous turn alone.)
            let keep = !self.fast_table
                && self.clothoid_turns()
                && end == End::Cruise
                && mv.cells == 1
                && entry > 0;
            let sprint = self.cfg.search_sprint_speed as u32;
            let (top, last) = if keep {
                (entry, entry)
            } else if !self.fast_table && end == End::Cruise && sprint > 0 {
                let top = self.tables.search.index_for(self.cfg.timer_hz, sprint);
                (top, self.idx.search_turn)
            } else {
                (self.straight_top(straight_um, entry, last), last)
            };
            self.queue_straight(straight_um, top, last, kind);
        }
        self.place = if end == End::Stop {
            Place::Centre
        } else {
            Place::Edge
        };
        // Outside fast runs a continuous turn's own cell is no straight
        // before the next move's turn (a search's one-cell turn leaves
        // none).
        let turned = !self.fast_table && entry > 0;
        self.last_cells = mv.cells.saturating_sub(turned as u8);
    }

    pub(super) fn queue_straight(&mut self, um: u64, top: u16, end: u16, kind: Straight) {
        let leg = Leg {
            steps: self.straight_steps(um),
            forward: true,
            profile: Profile::Ramp { top, end },
        };
        self.push(Segment {
            legs: [leg, leg],
            decide: kind == Straight::ToEdge,
            straight: Some(kind),
        });
    }

    /// Half a cell on to the centre, to rest, aligned on a front wall: no
    /// faster than the stop can still brake from in what the wall's near
    /// level leaves once it is confirmed. Faster, the fix cut the brake
    /// short: at 600 steps/s searches left their stops still moving,
    /// pivoted from there and came out of dead ends 6° off.
    pub(super) fn queue_stop(&mut self) {
        let (top, _) = self.cruise();
        let brake = self
            .steps(self.cfg.align_um as u64)
            .saturating_sub(STOP_MARGIN);
        let top = top.min(brake.min(u16::MAX as u32) as u16);
        self.queue_straight(self.cfg.cell_mm as u64 * 500, top, 0, Straight::Stop);
        self.place = Place::Centre;
    }

    /// A stop from cruise speed in the fewest steps the table allows.
    pub(super) fn queue_brake(&mut self) {
        let (top, _) = self.cruise();
        let v = self.cfg.search_speed as u64;
        let steps = v * v / (2 * self.cfg.search_accel.max(1) as u64) + 1;
        self.queue_straight(
            steps * self.cfg.step_nm as u64 / 1000,
            top,
            0,
            Straight::Plain,
        );
        self.place = Place::Centre;
    }

    /// A continuous 90° turn, to (nearly) the next cell's edge.
    fn queue_arc(&mut self, arc: TurnLegs) {
        self.push(Segment {
            legs: arc.legs,
            decide: false,
            straight: None,
        });
        self.place = Place::Edge;
    }

    /// Turning in place by `turn` (from rest, to rest).
    pub(super) fn queue_pivot(&mut self, turn: Rel) {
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
            straight: None,
        });
        self.place = Place::Centre;
    }
}
