//! Moves into motor legs: a straight of whole cells, a continuous 90° arc
//! with its lead-in and lead-out straights, a stop on the front wall, a
//! pivot, the shortest brake; the rounding of steps carried from one
//! straight to the next.

use super::Firmware;
use crate::brain::Move;
use crate::maze::Rel;
use crate::motion::motor::{Leg, Profile};
use crate::motion::queue::{Segment, Straight};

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

/// A quarter of the circumference of radius `r_um`, µm (π ≈ 355/113).
fn quarter_circle(r_um: u64) -> u64 {
    355 * r_um / 226
}

impl Firmware<'_> {
    pub(super) fn cruise(&self) -> (u16, u16) {
        if self.fast_table {
            (self.idx.fast_top, self.idx.fast_turn)
        } else {
            (self.idx.search, self.idx.search)
        }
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
        let exact = um as i64 * 1000 + self.residual_nm;
        let step = self.cfg.step_nm as i64;
        let steps = ((exact + step / 2) / step).max(0);
        self.residual_nm = exact - steps * step;
        steps as u32
    }

    pub(super) fn steps(&self, um: u64) -> u32 {
        ((um * 1000 + self.cfg.step_nm as u64 / 2) / self.cfg.step_nm as u64) as u32
    }

    /// Queues the segments of one move from the current place.
    pub(super) fn queue_move(&mut self, mv: Move, end: End) {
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
                    let kind = if self.read_walls().front {
                        Straight::LeadIn
                    } else {
                        Straight::Plain
                    };
                    self.queue_straight(lead, speed, speed, kind);
                }
                self.queue_arc(mv.turn);
                // The arc is drawn in by the inset; the straight after it
                // makes up the inset and the calibrated lag.
                let (inset, lag) = self.turn_calibration();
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
            let (top, turn) = self.cruise();
            let last = match end {
                End::Cruise => top,
                End::Turn => turn,
                End::Stop => 0,
            };
            let kind = if end == End::Stop {
                Straight::Stop
            } else {
                Straight::ToEdge
            };
            self.queue_straight(straight_um, top, last, kind);
        }
        self.place = if end == End::Stop {
            Place::Centre
        } else {
            Place::Edge
        };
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

    /// Half a cell on to the centre, to rest, aligned on a front wall.
    pub(super) fn queue_stop(&mut self) {
        let (top, _) = self.cruise();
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

    /// A continuous 90° turn at the current speed, to (nearly) the next
    /// cell's edge: its radius is drawn in by the calibrated inset.
    pub(super) fn queue_arc(&mut self, turn: Rel) {
        let (r1, r2) = self.cfg.turn_radii();
        let (inset, _) = self.turn_calibration();
        let drawn_in = |r: u64| r.saturating_add_signed(-inset);
        let (r1, r2) = (drawn_in(r1), drawn_in(r2));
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
