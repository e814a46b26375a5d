//! A continuous 90° turn's wheel legs, in one of two styles.
//!
//! - **Thesis** (§4.3): the outer wheel keeps its speed and the inner one
//!   drops to K = R1/R2 of it, eased over a fifth of its steps at each end.
//!   The centre slows by (1 − K)/2 as the turn begins, and the inner wheel
//!   brakes its side of the body from the straight's speed within a few
//!   steps: at speed its tyre slides (docs/physics.md, "Clothoid turns").
//! - **Clothoid**: the centre keeps the straight's speed; the outer wheel
//!   accelerates along the turn's table as the inner one decelerates, one
//!   index a step each, so the wheels' speeds part at that table's
//!   acceleration (over one yaw period, [`crate::Config::turn_accel`]) and
//!   the curvature grows linearly with the distance driven (a clothoid), is
//!   held, and falls back the same way. The clothoids move the turn:
//!   it meets its entry and exit lines like an arc of the same radius
//!   pushed inward by `p = L²/24R` and begun `L/2` earlier (L the
//!   clothoid's length), so the straights before and after it are
//!   shortened by [`TurnLegs::shorten_um`].

use super::accel::AccelTable;
use super::motor::{Leg, Profile};
use crate::maze::Rel;

/// A quarter of the circumference of radius `r_um`, µm (π ≈ 355/113).
pub(crate) fn quarter_circle(r_um: u64) -> u64 {
    355 * r_um / 226
}

/// A turn's legs and how it moves the straights beside it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TurnLegs {
    /// The left and right wheels' legs.
    pub legs: [Leg; 2],
    /// How much shorter the straights before and after the arc are than
    /// those of a circular arc of the design radius, µm (negative: longer).
    pub shorten_um: i32,
}

/// What a turn is made from ([`crate::Config::turn_geometry`]).
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    /// Radius of the axle midpoint's arc, µm.
    pub radius_um: u64,
    /// Half the track, µm.
    pub half_track_um: u64,
    /// Wheel travel per step, nm.
    pub step_nm: u64,
    /// Timer clock, Hz.
    pub timer_hz: u32,
    /// Clothoid turns (else the thesis').
    pub clothoid: bool,
}

impl Geometry {
    fn steps(&self, um: u64) -> u32 {
        ((um * 1000 + self.step_nm / 2) / self.step_nm) as u32
    }

    /// The legs of a 90° `turn` (left or right) entered at index `entry`
    /// of the run's `table`; a clothoid's wheels part along `turn_table`.
    pub fn arc(
        &self,
        table: &AccelTable,
        entry: u16,
        turn_table: &AccelTable,
        turn: Rel,
    ) -> TurnLegs {
        let (inner, outer, shorten_um) = if self.clothoid {
            let v = self.timer_hz / table.count(entry).max(1);
            self.clothoid_legs(turn_table, turn_table.index_for(self.timer_hz, v))
        } else {
            let (inner, outer) = self.thesis_legs(entry);
            (inner, outer, 0)
        };
        let legs = if turn == Rel::Left {
            [inner, outer]
        } else {
            [outer, inner]
        };
        TurnLegs { legs, shorten_um }
    }

    /// The thesis' turn: the outer wheel at the entry speed, the inner one
    /// scaled down to finish with it.
    fn thesis_legs(&self, entry: u16) -> (Leg, Leg) {
        let (r, b) = (self.radius_um, self.half_track_um);
        let (inner, outer) = (
            self.steps(quarter_circle(r.saturating_sub(b))).max(1),
            self.steps(quarter_circle(r + b)).max(1),
        );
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
        let outer_leg = Leg {
            steps: outer,
            forward: true,
            profile: Profile::Ramp {
                top: entry,
                end: entry,
            },
        };
        (inner_leg, outer_leg)
    }

    /// The clothoid turn from index `entry` of the turn's `table`: the
    /// wheels part to v·(R ± b)/R along it, hold there at those exact
    /// speeds as long as the quarter turn's step difference needs, and
    /// come back.
    fn clothoid_legs(&self, table: &AccelTable, entry: u16) -> (Leg, Leg, i32) {
        let f = self.timer_hz as u64;
        let speed = |i: u16| f / table.count(i).max(1) as u64;
        let (r, b) = (self.radius_um.max(1), self.half_track_um);
        let v = speed(entry).max(1);
        // Timer counts of the held speeds.
        let outer_count = f * r / (v * (r + b));
        let inner_count = f * r / (v * r.saturating_sub(b).max(1));
        // The peaks: the table's last index below the outer speed and its
        // first above the inner one.
        let up = table
            .index_for(self.timer_hz, (f / outer_count.max(1)) as u32)
            .max(entry);
        let down = table.index_for(self.timer_hz, (f / inner_count.max(1)) as u32);
        let down = if speed(down) * inner_count < f {
            down + 1
        } else {
            down
        }
        .min(entry);
        let (rise, fall) = ((up - entry) as i64, (entry - down) as i64);
        // The legs' steps: the outer one climbs entry+1 … up−1, holds at
        // the peak and comes down up−1 … entry (2·rise − 1 ramp steps);
        // the inner one falls entry−1 … down+1, holds, and climbs down+1
        // … entry. Their ramps take `a_o` and `a_i` timer counts.
        let ramp = |rise: i64| if rise > 0 { 2 * rise - 1 } else { 0 };
        let sum = |from: u16, to: u16| (from..=to).map(|i| table.count(i) as u64).sum::<u64>();
        let a_o = if up > entry {
            sum(entry + 1, up - 1) + sum(entry, up - 1)
        } else {
            0
        };
        let a_i = if down < entry {
            sum(down + 1, entry - 1) + sum(down + 1, entry)
        } else {
            0
        };
        // Steps the outer wheel must gain on the inner one, a quarter turn
        // about the axle midpoint: the ramps give some, the peaks the rest.
        let quarter = self.steps(quarter_circle(2 * b)) as i64;
        let held = quarter - (ramp(rise) - ramp(fall));
        if held < 0 || inner_count <= outer_count {
            // The ramps alone would turn too far.
            let (inner, outer) = self.thesis_legs(entry);
            return (inner, outer, 0);
        }
        // Both legs take the same time (else the wheels start the next
        // straight apart in time, and its speed turns that into heading):
        // a_o + n_o·C_o = a_i + n_i·C_i with n_o − n_i = held; the inner
        // peak's count then takes up the rounding of n_i.
        let co = outer_count;
        let outer_time = |n_o: u64| a_o + n_o * co;
        let n_inner = ((outer_time(held as u64) as i64 - a_i as i64).max(0) as u64
            + (inner_count - co) / 2)
            / (inner_count - co);
        let n_inner = n_inner.max(1);
        let n_outer = n_inner + held as u64;
        let ci = (outer_time(n_outer).saturating_sub(a_i) + n_inner / 2) / n_inner;
        let leg = |steps: u64, peak: u16, count: u64| Leg {
            steps: steps.max(1) as u32,
            forward: true,
            profile: Profile::Turn {
                peak,
                end: entry,
                count: count.min(u32::MAX as u64) as u32,
            },
        };
        let inner = leg(ramp(fall) as u64 + n_inner, down, ci);
        let outer = leg(ramp(rise) as u64 + n_outer, up, co);
        // The clothoid: the centre's travel over one ramp, L = (rise +
        // fall)/2 steps; the arc is begun and ended L/2 + L²/24R early.
        let l_um = (rise + fall) as u64 * self.step_nm / 2000;
        let shift = l_um / 2 + l_um * l_um / (24 * r);
        (inner, outer, shift.min(i32::MAX as u64) as i32)
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use crate::config::{Config, Tables};
    use crate::mock::THESIS;
    use crate::motion::motor::Counts;
    use std::vec::Vec;

    /// Where a right turn's pulses put the axle midpoint, kinematically:
    /// from the turn's lead-in start at the cell's entry edge (x = 0, on
    /// the corridor's centre line), the lead-in, the arc, and the same
    /// straight out; mm and degrees.
    fn turn_end(cfg: &Config, fast: bool) -> (f64, f64, f64) {
        let tables = Tables::new(cfg);
        let (table, turn_table, speed) = if fast {
            (&tables.fast, &tables.fast_turn, cfg.fast_turn_speed)
        } else {
            (&tables.search, &tables.search_turn, cfg.search_turn_speed)
        };
        let f = cfg.timer_hz as f64;
        let entry = table.index_for(cfg.timer_hz, speed);
        let clothoid = if fast {
            cfg.fast_clothoid_turns
        } else {
            cfg.search_clothoid_turns
        };
        let arc = cfg
            .turn_geometry(0, clothoid, fast)
            .arc(table, entry, turn_table, Rel::Right);
        let step = cfg.step_nm as f64 / 1e6;
        let b = cfg.track_um as f64 / 1000.0;
        let lead = cfg.turn_straight(fast) as f64 / 1000.0 - arc.shorten_um as f64 / 1000.0;
        // Both wheels at speed at the arc's start.
        let mut events = Vec::new();
        for (w, leg) in arc.legs.iter().enumerate() {
            let mut counts = Counts::at_speed(table, turn_table, entry);
            let mut t = 0.0;
            for c in counts.leg(*leg) {
                t += c as f64 / f;
                events.push((t, w));
            }
        }
        // Both legs end together: the next straight's wheels start in step.
        let ends = [0, 1].map(|w| {
            events
                .iter()
                .filter(|e| e.1 == w)
                .map(|e| e.0)
                .fold(0.0, f64::max)
        });
        assert!((ends[0] - ends[1]).abs() < 20e-6, "legs end {ends:?} s");
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut x, mut y, mut th) = (lead, 0.0f64, 0.0f64);
        for (_, w) in events {
            // A right turn: the left wheel is the outer one.
            let dth = if w == 0 { -step / b } else { step / b };
            th += dth / 2.0;
            x += step / 2.0 * th.cos();
            y += step / 2.0 * th.sin();
            th += dth / 2.0;
        }
        // The straight out, to the next cell's edge.
        x += lead * th.cos();
        y += lead * th.sin();
        (x, y, th.to_degrees())
    }

    #[test]
    fn a_clothoid_turn_ends_on_the_next_corridors_centre_line_at_its_edge() {
        // The next corridor's centre line is x = 90 mm, its edge y = −90.
        // The straights' shortening here is 7–21 mm.
        for (speed, fast) in [(200, false), (300, true), (450, true), (550, true)] {
            let cfg = Config {
                search_clothoid_turns: true,
                fast_clothoid_turns: true,
                fast_turn_speed: speed,
                search_speed: if fast { THESIS.search_speed } else { speed },
                search_turn_speed: if fast {
                    THESIS.search_turn_speed
                } else {
                    speed
                },
                yaw_half_period_us: 46_200,
                ..THESIS
            };
            let (x, y, th) = turn_end(&cfg, fast);
            std::println!("{speed} steps/s: ends at ({x:.2}, {y:.2}) mm, {th:.3}°");
            // The peaks' speeds fall between the table's, so the ramps'
            // times differ by a little; the thesis' own turn ends 1.2 mm
            // inside and 0.7 mm short in this measure.
            assert!((x - 90.0).abs() < 1.0, "{speed}: {x} off the centre line");
            assert!((y + 90.0).abs() < 1.5, "{speed}: {y} off the edge");
            assert!((th + 90.0).abs() < 0.2, "{speed}: heading {th}");
        }
    }
}
