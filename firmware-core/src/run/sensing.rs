//! The five receivers: the wall vote at a decision, posture correction on
//! straights (§4.1), and position fixes from post edges and the front
//! wall, each debounced against dropouts and glints.

use super::Firmware;
use crate::board::{
    DIAG_CLOSE, FRONT_EDGE, FRONT_NEAR, FRONT_WALL, SENSORS, SIDE_FAR, SIDE_NEAR, SIDE_NONE,
};
use crate::brain::Walls;
use crate::motion::motor::Motor;

/// IR samples in a row that must agree before the firmware acts on them:
/// the same posture correction, a post's face, the front wall's distance.
/// A receiver that drops out (or sees a glint) for fewer samples is
/// ignored.
pub(super) const DEBOUNCE: u8 = 3;

/// IR samples (at most 16) whose majority gives the walls at a decision.
pub(super) const VOTE: u8 = 16;

/// A sensor change that fixes the mouse's position once it has held for
/// [`DEBOUNCE`] samples.
#[derive(Clone, Copy)]
pub(super) struct Pending {
    /// The sensor that changed.
    sensor: usize,
    /// Axle to the next cell edge (or, for [`FRONT_NEAR`], travel left to
    /// the stop point) when it changed, µm.
    distance_um: u32,
    /// The odometer when it changed.
    odometer: u32,
    /// What the sensor reports since it changed: a wall seen (side
    /// sensors), [`FRONT_EDGE`] or [`FRONT_NEAR`] (front).
    state: bool,
    /// Samples it has held.
    held: u8,
    /// Front wall alignment on a stopping straight (else a cell edge).
    stop: bool,
}

impl Firmware<'_> {
    /// The IR sample interrupt: the five receivers' codes (table 4.2).
    pub fn on_sensors(&mut self, levels: [u8; SENSORS]) {
        self.previous = core::mem::replace(&mut self.levels, levels);
        let walls = [
            levels[0] != SIDE_NONE,
            levels[2] & FRONT_WALL != 0,
            levels[4] != SIDE_NONE,
        ];
        for (seen, wall) in self.seen.iter_mut().zip(walls) {
            *seen = *seen << 1 | wall as u16;
        }
        self.samples = self.samples.saturating_add(1).min(VOTE);
        self.align_on_front_wall();
        self.align_on_wall_edges();
        self.confirm_pending();
        self.correct_posture();
    }

    /// The walls by the majority of the last [`VOTE`] samples (a tie is a
    /// wall): a receiver that drops out or sees a glint for a moment does
    /// not change the map.
    pub(super) fn read_walls(&self) -> Walls {
        let n = self.samples.max(1) as u32;
        let window = if n >= VOTE as u32 {
            u16::MAX
        } else {
            (1u16 << n) - 1
        };
        let wall = |i: usize| 2 * (self.seen[i] & window).count_ones() >= n;
        Walls {
            left: wall(0),
            front: wall(1),
            right: wall(2),
        }
    }

    /// Thesis §4.1: with a front wall ahead the diagonals see it and are
    /// ignored; with both side walls the diagonals say which is too close;
    /// with one side wall that side's sensor alone says "too far". One
    /// motor's timer then skips one step.
    pub(super) fn correct_posture(&mut self) {
        if !self.both(|s| s.straight && !s.align) {
            return;
        }
        let [l, dl, f, dr, r] = self.levels;
        // The diagonals see a front wall only once it is near (at the last
        // part of the cell that it closes).
        let diagonals = f & FRONT_EDGE == 0;
        // Too close to a wall, the side sensor sees it near as well: a
        // diagonal that says "close" alone is not believed (a stuck
        // receiver, a glint).
        let close_l = diagonals && dl & DIAG_CLOSE != 0 && l == SIDE_NEAR;
        let close_r = diagonals && dr & DIAG_CLOSE != 0 && r == SIDE_NEAR;
        let steer_right = close_l || (r == SIDE_FAR && l != SIDE_FAR);
        let steer_left = close_r || (l == SIDE_FAR && r != SIDE_FAR);
        // The receivers are noisy: a correction needs the same request in
        // DEBOUNCE samples in a row.
        let want: i8 = match (steer_left, steer_right) {
            (true, false) => -1,
            (false, true) => 1,
            _ => 0,
        };
        if want != 0 && want == self.request.0 {
            self.request.1 = self.request.1.saturating_add(1);
        } else {
            self.request = (want, 1);
        }
        if want == 0 || self.request.1 < DEBOUNCE || self.since_skip < self.cfg.posture_gap {
            return;
        }
        let motor = if want < 0 { Motor::Left } else { Motor::Right };
        let m = motor as usize;
        // The thesis skips a whole step. Faster than the search speed a
        // skipped pulse would jolt the rotor out of step, so the step is
        // dropped smoothly: eight intervals each 1/8 longer, one step fewer,
        // only while cruising (so that the leg still ends on time and both
        // wheels start their next legs together).
        let fast =
            self.drives[m].counts_now(self.table()) < self.cfg.timer_hz / self.cfg.search_speed;
        let done = if fast {
            let d = &mut self.drives[m];
            let lagged = d.cruising(8) && d.lag(8);
            if lagged {
                d.set_remaining(d.remaining() - 1);
            }
            lagged
        } else {
            self.drives[m].skip_next()
        };
        if done {
            self.since_skip = 0;
            // One step fewer shortens the centre's travel by half a step:
            // every second one, both legs get a step more.
            self.half_steps_owed += 1;
            if self.half_steps_owed == 2 {
                self.half_steps_owed = 0;
                for d in &mut self.drives {
                    d.set_remaining(d.remaining() + 1);
                }
            }
        }
    }

    /// On a straight, a side sensor that starts or stops seeing a wall is
    /// at a post's face, and a front sensor that first reports
    /// [`FRONT_EDGE`] is a known distance from the wall: the distance to
    /// the next cell edge is then known. Once the change has held for
    /// [`DEBOUNCE`] samples, the legs' remaining steps are set to it
    /// (within 15 mm), less the steps made meanwhile.
    pub(super) fn align_on_wall_edges(&mut self) {
        let mut changed = [false; 3];
        for (k, &i) in [0, 2, 4].iter().enumerate() {
            let change = self.state_of(&self.previous, i) != self.state_of(&self.levels, i);
            // Only a change from a state that had held counts: a sensor
            // coming back from a dropout is not at a post.
            changed[k] = change && self.held[k] >= DEBOUNCE;
            self.held[k] = if change {
                1
            } else {
                self.held[k].saturating_add(1)
            };
        }
        if !self.both(|s| s.straight && !s.align) {
            return;
        }
        for (k, i) in [(0, 0), (2, 4)] {
            if changed[k] {
                let edge = if self.state_of(&self.levels, i) {
                    self.cfg.edge_at_wall_start_um
                } else {
                    self.cfg.edge_at_wall_end_um
                };
                self.watch(i, edge, false);
            }
        }
        if changed[1] && self.state_of(&self.levels, 2) {
            self.watch(2, self.cfg.edge_at_front_um, false);
        }
    }

    /// What a sensor's code says for alignment: a wall seen (side
    /// sensors), [`FRONT_EDGE`] (front).
    pub(super) fn state_of(&self, codes: &[u8; SENSORS], sensor: usize) -> bool {
        if sensor == 2 {
            codes[2] & FRONT_EDGE != 0
        } else {
            codes[sensor] != SIDE_NONE
        }
    }

    /// A change of `sensor` to confirm; it replaces one still being
    /// confirmed.
    pub(super) fn watch(&mut self, sensor: usize, distance_um: u32, stop: bool) {
        self.pending = Some(Pending {
            sensor,
            distance_um,
            odometer: self.odometer,
            state: stop || self.state_of(&self.levels, sensor),
            held: 0,
            stop,
        });
    }

    /// Counts a pending change's samples, drops it when its sensor no
    /// longer agrees or its straight has ended, and applies it once it has
    /// held for [`DEBOUNCE`] samples.
    pub(super) fn confirm_pending(&mut self) {
        let Some(mut p) = self.pending else { return };
        let holds = if p.stop {
            self.levels[2] & FRONT_NEAR != 0 && self.both(|s| s.align)
        } else {
            self.both(|s| s.straight && !s.align)
                && self.state_of(&self.levels, p.sensor) == p.state
        };
        if !holds {
            if p.stop {
                // A glint: the next "wall near" is watched again.
                self.aligned = false;
            }
            self.pending = None;
            return;
        }
        p.held += 1;
        if p.held < DEBOUNCE {
            self.pending = Some(p);
            return;
        }
        self.pending = None;
        let step = self.cfg.step_nm as i64;
        let moved = self.odometer.wrapping_sub(p.odometer) as i64 * step;
        let left_now = p.distance_um as i64 * 1000 - moved;
        if p.stop {
            let left = ((left_now.max(0) + step / 2) / step).max(1) as u32;
            for d in &mut self.drives {
                d.set_remaining(left);
            }
            return;
        }
        let cell_nm = self.cfg.cell_mm as i64 * 1_000_000;
        let left_nm = self.drives[0].remaining() as i64 * step;
        let to_edge = match left_nm % cell_nm {
            0 => cell_nm,
            r => r,
        };
        let error = left_now - to_edge;
        if left_now <= 0 || error.abs() > 15_000_000 || left_nm + error < 0 {
            return;
        }
        let shift = (error + error.signum() * step / 2) / step;
        for d in &mut self.drives {
            // Never so short that the leg cannot slow down in time.
            let least = d.braking_steps() as i64 + 1;
            let r = (d.remaining() as i64 + shift).max(least.min(d.remaining() as i64));
            d.set_remaining(r.max(1) as u32);
        }
    }

    /// On a stopping straight, the first "wall near" from the front sensor
    /// (once confirmed) fixes the distance left to the stop point.
    pub(super) fn align_on_front_wall(&mut self) {
        if self.aligned || self.levels[2] & FRONT_NEAR == 0 || !self.both(|s| s.align) {
            return;
        }
        self.aligned = true;
        self.watch(2, self.cfg.align_um, true);
    }
}
