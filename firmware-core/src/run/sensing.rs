//! The five receivers: the schedule of their settings, the wall vote at a
//! decision, posture correction on straights (§4.1), and position fixes
//! from post edges and the front wall, each debounced against dropouts and
//! glints.

use super::Firmware;
use crate::board::Board;
use crate::board::{
    DIAG_CLOSE, FRONT_EDGE, FRONT_EDGE_FAST, FRONT_NEAR, FRONT_WALL, SENSORS, SIDE_FAR, SIDE_NEAR,
    SIDE_NONE,
};
use crate::brain::Walls;
use crate::motion::motor::Motor;
use crate::motion::queue::Straight;

/// IR periods in a row that must agree before the firmware acts on them:
/// the same posture correction, a post's face, the front wall's distance.
/// A receiver that drops out (or sees a glint) for fewer samples is
/// ignored.
pub(super) const DEBOUNCE: u8 = 3;

/// IR periods a sensor's state must hold before and after a change that
/// fixes the position: [`DEBOUNCE`] for the front (U3), twice that for a
/// side receiver, whose "no wall" is both its levels reading nothing (each
/// read every other period). The stop on the front wall is the front's.
fn hold(sensor: usize) -> u8 {
    if sensor == 2 { DEBOUNCE } else { 2 * DEBOUNCE }
}

/// Reads of the front's edge level that confirm its change (the one that
/// reported it among them), and reads missing it that drop the change.
const EDGE_READS: u8 = 2;

/// How far, µm, a position fix may move the cell edge from where the
/// odometer puts it.
const FIX_MOST_UM: i64 = 15_000;

/// How far, µm, the front wall's near level may move a stop from where
/// the odometer puts it. The level (60 mm) shows 31 mm before the centre,
/// 59 mm into the half-cell stop: a receiver stuck on reads it as the
/// stop begins, 59 mm early, and is not believed. A mouse up to 40 mm off
/// its count is put right (at 20 % dropouts a search came to a dead end
/// 17 mm ahead of it, beyond the 15 mm a post's fix may move an edge,
/// stopped 24 mm past the centre and turned about into the walls).
const STOP_FIX_MOST_UM: i64 = 40_000;

/// How far, µm, a position fix may move the cell edge within half a cell
/// of the one before it on the same straight.
const AGREE_UM: i64 = 8_000;

/// Net posture corrections the receivers may ask for on one straight of a
/// fast run: 5 steps of difference between the wheels turn the mouse by
/// 3.1° (step/track, 0.625° each), which still takes it 9.8 mm across in
/// a cell. At the fast run's speeds the mouse crosses its line before the
/// receivers say so, and the heading a straight ends with rides through
/// the turns after it: a staircase of turns turns its whole path by it.
/// Over the classic mazes' fast-run turns (docs/physics.md, "The fast
/// runs' steering bound"), of 10 634 at 5, 17 were entered more than 3°
/// off and 31 more than 15 mm beside their line; 8 (to session 26) left
/// 129 and 93, 6 72 and 78, 4 14 and 55. The search,
/// which has no bound, needs all its corrections to take out what its
/// turns leave.
pub(super) const STEER_MOST: i8 = 5;

/// Left wheel steps of straight at speed (a cell and a half) over which a
/// diagonal that reads "close" in every steady read is taken to be stuck
/// (the arcs between the straights not counted, and not breaking the run:
/// a sprinting search's straights between its turns are shorter than
/// this).
/// It reads close only with the mouse 8 mm or more off its line toward
/// that wall (97.6 mm to the wall's face along the beam on the line,
/// against its 86.3 mm), or with a front wall near; over the classic
/// mazes, with and without 20 % dropouts, no search's healthy diagonal
/// read close that long.
const DIAGONAL_STUCK_STEPS: u32 = 344;

/// Steady reads at speed in a row, among those where a side receiver
/// reads its wall far, in which that side's diagonal reads "close": then
/// the diagonal is found stuck. Far means the mouse is 8 mm or more off
/// its line away from that wall, and close that it is 8 mm or more toward
/// it (or turned 8° toward it): both at once take a heading of 18° toward
/// the wall (worked out from the beams' geometry, not measured), which no
/// straight at speed has. A healthy diagonal reads not close in such a
/// read and clears the count.
const DIAGONAL_AGAINST: u8 = 6;

/// The largest share, ‰, of the walls' readings the side receivers may
/// have missed ([`crate::Receivers`]) for a diagonal's reads against
/// them to count ([`DIAGONAL_AGAINST`]): a receiver that drops out reads
/// its wall far whenever its near level is lost twice in a row, and
/// without this share counting, at 20 % dropouts healthy diagonals were
/// found stuck in 56 of the 42-maze sample's 210 runs of the dropout
/// sweep (none in the 415 classic mazes without faults).
const AGAINST_MISSED_PERMILLE: u32 = 20;

/// What the posture knows of one diagonal receiver's health.
#[derive(Clone, Copy, Default)]
pub(super) struct Diagonal {
    /// The odometer at its last steady read on a straight at speed, if
    /// it read "close" there.
    close_at: Option<u32>,
    /// Steps of straight at speed over which it has read "close" in
    /// every steady read since it last read otherwise (the arcs and
    /// pivots between straights not counted).
    close_steps: u16,
    /// Reads in a row, of those with its side's wall far, it read close
    /// ([`DIAGONAL_AGAINST`]).
    against: u8,
    /// Found stuck: it is not read again this competition.
    stuck: bool,
}

/// Most posture corrections owed to a heading at once (5°): a measured
/// heading beyond it is not one post line (see `measure_heading`), and an
/// [`Episode`] turns back at most that much.
const OWED_MOST: i32 = 8;

/// Steps before a search clothoid's end (of the wheel with more left)
/// from which the front sensor's readings count in the next decision's
/// vote: 25 steps, 20 mm, over which the heading comes within about 7°
/// of the new one (worked out from the clothoid's yaw-rate ramp, not
/// measured). The arc's 23 mm lead-out alone left the vote about 13
/// readings, and at 20 % dropouts a front wall was read open in one of
/// them (4 of 13 seen, `AAMC22Maze`).
const ARC_FRONT: u32 = 25;

/// Wall readings (at most 32) whose vote gives the walls at a decision:
/// those since the side sensors passed the post into the cell about to be
/// entered (at 200 steps/s about 80 readings, at 0.5 m/s 27; the front's
/// after a search clothoid from the arc's last [`ARC_FRONT`] steps), else the
/// last 32 at rest. A glint shorter than 3/8 of them, or dropouts of up
/// to 5/8, do not change the map (see `read_walls`).
pub(super) const VOTE: u8 = 32;

/// The posture corrections to one side since the receivers said the mouse
/// had left its line, over the distance since.
///
/// Back over the same edge of its band, the mouse has moved as far across
/// one way as the other, so its heading when it left was minus the mean of
/// what the corrections had turned it by (in steps, over distance), and
/// its heading now is the corrections' excess over that mean. The thesis'
/// rule keeps it, and it carries the mouse across to the other side (a
/// correction is a step, 0.6°; a cell of them, 12°): the firmware turns
/// it back, in fast runs too since they turn in clothoids (session 16):
/// a straight's heading is carried through the staircase after it, and
/// with the turn back 414 of the 415 classic mazes ended cleanly against
/// 412 (a first form in session 10, with the thesis' turns and the codes
/// as read, gave 408 against 412). [`STEER_MOST`] still bounds a fast
/// straight's corrections.
#[derive(Clone, Copy, Default)]
pub(super) struct Episode {
    /// The side the corrections steer to (+ right), 0 when none.
    side: i8,
    /// Corrections made since it began.
    steered: i8,
    /// The odometer when last counted.
    at: u32,
    /// The corrections made, times the steps driven with them.
    sum: i32,
    /// Steps driven since it began.
    len: u32,
    /// IR periods in a row the receivers have said the mouse is on its
    /// line (a period they say nothing, no wall seen, does not count).
    on_line: u8,
}

/// IR periods in a row the receivers must say the mouse is back on its
/// line before it turns back an [`Episode`]'s heading: a receiver that
/// drops out while the other sees its wall says so too, and at 20 %
/// dropouts 12 periods (6 of its far level) drop out together once in
/// 15 000 periods.
const ON_LINE: u8 = 4 * DEBOUNCE;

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
    /// sensors), the run's edge level or [`FRONT_NEAR`] (front).
    state: bool,
    /// Samples it has held (the front's edge level: its reads that saw
    /// the edge).
    held: u8,
    /// The front's edge level: its reads that missed the edge since.
    missed: u8,
    /// Front wall alignment on a stopping straight (else a cell edge).
    stop: bool,
}

impl Firmware<'_> {
    /// The IR interrupt: whether each receiver detected at the setting
    /// asked for in this period. The codes are the levels read in this
    /// period or the last (an older one is not known: not detected); the
    /// vote takes a wall receiver's reading when its wall level was read.
    /// Ends by asking for the next period's settings.
    pub fn on_sensors<B: Board>(&mut self, detected: [bool; SENSORS], hw: &mut B) {
        let mut levels = [0u8; SENSORS];
        // The codes as the posture reads them: a level read in
        // this period or the last, detected in either of its last two
        // reads.
        let mut steady = [0u8; SENSORS];
        let mut fired = [0u8; SENSORS];
        for i in 0..SENSORS {
            let bit = 1u8 << self.asked[i];
            fired[i] = bit;
            self.read_before[i] = (self.read_before[i] & !bit) | (self.read[i] & bit);
            if detected[i] {
                self.read[i] |= bit;
            } else {
                self.read[i] &= !bit;
            }
            let fresh = bit | self.fired_before[i];
            levels[i] = self.read[i] & fresh;
            steady[i] = (self.read[i] | self.read_before[i]) & fresh;
        }
        self.fired_before = fired;
        self.previous = core::mem::replace(&mut self.levels, levels);
        let voting = self.sees_next_cell();
        let front_voting = voting || self.front_sees_next_cell();
        if voting && !self.voting {
            self.samples[0] = 0;
            self.samples[2] = 0;
        }
        if front_voting && !self.front_voting {
            self.samples[1] = 0;
        }
        self.voting = voting;
        self.front_voting = front_voting;
        // The wall levels: the side receivers' far one, the front's wall one.
        for (k, i) in [(0, 0), (1, 2), (2, 4)] {
            let on = if k == 1 { front_voting } else { voting };
            if on && fired[i] & 1 != 0 {
                self.seen[k] = self.seen[k] << 1 | (levels[i] & 1) as u32;
                self.samples[k] = self.samples[k].saturating_add(1).min(VOTE);
            }
        }
        self.align_on_front_wall();
        self.align_on_wall_edges();
        self.restart_on_wall_end(fired);
        self.confirm_pending();
        self.correct_posture(steady);
        self.periods = self.periods.wrapping_add(1);
        self.asked = self.schedule();
        hw.ir_settings(self.asked);
    }

    /// The settings for the next period: the side receivers alternate
    /// their far and near levels (the posture needs both, the vote the
    /// far one), the diagonals have one, the front alternates its wall
    /// level with this run's edge level, or on a straight that stops on
    /// the front wall with its near level (the stop is timed by it).
    fn schedule(&self) -> [u8; SENSORS] {
        let k = self.periods & 1;
        let front = match (k, self.both(|s| s.is(Straight::Stop))) {
            (0, _) => 0,
            (_, true) => 3,
            (_, false) => self.front_edge().0.trailing_zeros() as u8,
        };
        [k, 0, front, 0, k]
    }

    /// The front's edge level this run reads, where its turns leave a
    /// straight before a cell edge: its code bit (bit k is setting k), and
    /// the axle's distance to the edge when it first reports.
    fn front_edge(&self) -> (u8, u32) {
        if self.fast_table {
            (FRONT_EDGE_FAST, self.cfg.fast_edge_at_front_um)
        } else {
            (FRONT_EDGE, self.cfg.edge_at_front_um)
        }
    }

    /// Whether the wall sensors see the cell about to be entered: at
    /// rest, or on a straight whose end (the cell edge) is nearer than the
    /// post the side sensors pass into that cell at.
    fn sees_next_cell(&self) -> bool {
        let m = self.longer_leg();
        match &self.current[m] {
            None => true,
            Some(seg) if seg.straight.is_some() => {
                self.drives[m].remaining() as u64 * self.cfg.step_nm as u64
                    <= self.cfg.edge_at_wall_end_um as u64 * 1000
            }
            Some(_) => false,
        }
    }

    /// Whether the front sensor sees the front wall of the cell a search
    /// clothoid turns into: over the arc's last steps, where the heading
    /// is near the new one (the side sensors still look across the turn).
    fn front_sees_next_cell(&self) -> bool {
        if self.fast_table || !self.cfg.search_clothoid_turns {
            return false;
        }
        let m = self.longer_leg();
        self.current[m].is_some_and(|s| s.straight.is_none() && s.legs[m].profile.on_turn_table())
            && self.drives[m].remaining() <= ARC_FRONT
    }

    /// The motor with more of its leg left.
    fn longer_leg(&self) -> usize {
        if self.drives[0].remaining() >= self.drives[1].remaining() {
            0
        } else {
            1
        }
    }

    /// The walls from the vote's wall readings: a wall where at least 3/8
    /// of them saw it. A reading misses a wall (a dropout) far more often
    /// than it sees one that is not there (a 20 ms glint is 8 of 32), so
    /// the threshold is below half: at 20 % dropouts a wall at the edge
    /// of the far level's range, seen in 60 % of its readings, is seen in
    /// under half.
    pub(super) fn read_walls(&self) -> Walls {
        let wall = |i: usize| {
            let n = self.samples[i].max(1) as u32;
            8 * self.seen_in(i, n) >= 3 * n
        };
        Walls {
            left: wall(0),
            front: wall(1),
            right: wall(2),
        }
    }

    /// Of wall sensor `i`'s last `n` readings (0 left, 1 front, 2 right),
    /// those that saw a wall.
    fn seen_in(&self, i: usize, n: u32) -> u32 {
        let window = if n >= 32 { u32::MAX } else { (1u32 << n) - 1 };
        (self.seen[i] & window).count_ones()
    }

    /// Whether the side receivers missed more than `permille` ‰ of their
    /// readings of the walls the search found.
    pub(super) fn missed_more_than(&self, permille: u32) -> bool {
        let (reads, missed) = self.wall_reads;
        // Both under 2¹⁶: no overflow.
        missed as u32 * 1000 > permille * reads as u32
    }

    /// Counts the side receivers' wall readings of the walls the vote
    /// found in `walls`, and those that missed them.
    pub(super) fn count_misses(&mut self, walls: Walls) {
        for (k, wall) in [(0, walls.left), (2, walls.right)] {
            let n = self.samples[k] as u32;
            if wall && n > 0 {
                let missed = n - self.seen_in(k, n);
                let (reads, misses) = &mut self.wall_reads;
                if *reads >= 1 << 15 {
                    *reads >>= 1;
                    *misses >>= 1;
                }
                // n ≤ 32: no overflow below 2¹⁵ + 32.
                *reads += n as u16;
                *misses += missed as u16;
            }
        }
    }

    /// A side wall that ends while the vote runs, and stays ended twice as
    /// long as a post's face must, is the post into the cell about to be
    /// entered, passed later than the mouse believed: the readings before
    /// it were of the cell it is leaving, so that side's vote starts again
    /// at the post. Ended for as long as a face (three far reads), it may
    /// be three reads lost in a row (one period in 125 at 20 % dropouts),
    /// and a vote restarted by them a few readings before the decision
    /// read the wall open.
    fn restart_on_wall_end(&mut self, fired: [u8; SENSORS]) {
        for (s, k, i) in [(0, 0, 0), (1, 2, 4)] {
            let (ended, since) = &mut self.wall_end[s];
            if fired[i] & 1 != 0 {
                *since = since.saturating_add(1);
            }
            if self.voting && *ended && self.held[k] == 2 * hold(i) {
                self.samples[k] = self.samples[k].min(*since);
            }
        }
    }

    /// Thesis §4.1: with a front wall ahead the diagonals see it and are
    /// ignored; with both side walls the diagonals say which is too close;
    /// with one side wall that side's sensor alone says "too far". One
    /// motor then falls a step behind (the thesis skips the step; here it
    /// is dropped gently, at speed in two halves where they fit). It reads
    /// the `steady` codes.
    pub(super) fn correct_posture(&mut self, steady: [u8; SENSORS]) {
        // A fast run's stop on the front wall is a straight too: its
        // last, into the goal, may be many cells long (the search's stops
        // are half a cell, without posture as the thesis drove them).
        let stop = self.fast_table && self.both(|s| s.is(Straight::Stop));
        if !stop && !self.both(|s| s.at_speed()) {
            // A run of "close" is counted on straights at speed: an arc's
            // or a pivot's steps do not count toward it.
            for d in &mut self.diagonals {
                d.close_at = None;
            }
            return;
        }
        // The diagonals see a front wall only once it is near (at the last
        // part of the cell that it closes). A stop reads the front's wall
        // level, not its edge level: there the diagonals are ignored once
        // the wall is within 200 mm.
        let f = steady[2];
        let diagonals = if stop {
            f & FRONT_WALL == 0
        } else {
            f & self.front_edge().0 == 0
        };
        let steady = self.trust_diagonals(steady, diagonals);
        // Both runs read the receivers steady: a burst lost hides no
        // level, where a near level lost would read "too far" and steer
        // the mouse off its line (docs/faults.md, "Dropouts in the
        // search"; in fast runs since session 16, docs/physics.md,
        // "Clothoid fast runs").
        let [l, dl, _, dr, r] = steady;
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
        if want == self.request.0 {
            self.request.1 = self.request.1.saturating_add(1);
        } else {
            self.request = (want, 1);
        }
        let in_band = !steer_left && !steer_right && (l != SIDE_NONE || r != SIDE_NONE);
        self.follow_episode(in_band);
        if self.since_correction < self.cfg.posture_gap || self.since_correction < self.timed_gap()
        {
            return;
        }
        // A measured heading first: it is what carries the mouse off centre.
        if self.heading_owed != 0 {
            let want = self.heading_owed.signum();
            if self.steer(want) {
                self.heading_owed -= want;
            }
            return;
        }
        // Counted in fast runs only, where it is bounded (the search's is
        // not, and would overflow on a long straight).
        let limited = self.fast_table && (self.steered + want).abs() > STEER_MOST;
        if want == 0 || self.request.1 < DEBOUNCE || limited {
            return;
        }
        if self.steer(want) {
            if self.fast_table {
                self.steered += want;
            }
            if self.episode.side == want {
                self.episode.steered = self.episode.steered.saturating_add(want);
            }
        }
    }

    /// [`crate::Config::posture_gap_us`] in left-motor steps at the speed it
    /// steps at now (0 without one; worked out only once the step gap has
    /// passed).
    fn timed_gap(&self) -> u16 {
        if self.cfg.posture_gap_us == 0 {
            return 0;
        }
        let counts = self.drives[0].counts_now(self.table_of(0)).max(1);
        let ticks = self
            .cfg
            .posture_gap_us
            .saturating_mul(self.cfg.timer_hz / 1_000_000);
        (ticks / counts).min(u16::MAX as u32) as u16
    }

    /// `steady` with a diagonal found stuck read as never close. A
    /// diagonal is found stuck when it reads "close" in every steady read
    /// over [`DIAGONAL_STUCK_STEPS`] of a search's straights, or when it
    /// reads close against its side receiver ([`DIAGONAL_AGAINST`]; only
    /// where no front wall is near, `front_clear`, as the diagonals see
    /// it there): believed, a stuck one rode the mouse 8 mm off its line,
    /// its heading swinging by up to 10°, and walls were read into the map
    /// that are not there. The first test is the search's only: a fast
    /// run's posture is held to [`STEER_MOST`], and on 9 of the 415
    /// classic mazes a healthy diagonal read close over a cell and a half
    /// of a fast run's straight. The second needs no long straight: in
    /// the turns around the goal a stuck diagonal steered each short
    /// straight until the heading was 7° off.
    fn trust_diagonals(&mut self, mut steady: [u8; SENSORS], front_clear: bool) -> [u8; SENSORS] {
        let sides_sure = !self.missed_more_than(AGAINST_MISSED_PERMILLE);
        for (k, sensor, side) in [(0, 1, 0), (1, 3, 4)] {
            let d = &mut self.diagonals[k];
            let close = steady[sensor] & DIAG_CLOSE != 0;
            if !close || self.fast_table {
                (d.close_at, d.close_steps) = (None, 0);
            } else {
                if let Some(at) = d.close_at {
                    let moved = self.odometer.wrapping_sub(at).min(u16::MAX as u32) as u16;
                    d.close_steps = d.close_steps.saturating_add(moved);
                }
                d.close_at = Some(self.odometer);
                d.stuck |= d.close_steps as u32 > DIAGONAL_STUCK_STEPS;
            }
            if sides_sure && front_clear && steady[side] == SIDE_FAR {
                d.against = if close {
                    d.against.saturating_add(1)
                } else {
                    0
                };
                d.stuck |= d.against >= DIAGONAL_AGAINST;
            }
            if d.stuck {
                steady[sensor] = 0;
            }
        }
        steady
    }

    /// Counts the corrections of an [`Episode`]; when the receivers say
    /// the mouse is back inside its band, owes the heading left over.
    fn follow_episode(&mut self, in_band: bool) {
        let e = &mut self.episode;
        let moved = self.odometer.wrapping_sub(e.at);
        e.at = self.odometer;
        if e.side != 0 {
            e.sum = e.sum.saturating_add(e.steered as i32 * moved as i32);
            e.len = e.len.saturating_add(moved);
        }
        let (want, held) = self.request;
        if in_band {
            e.on_line = e.on_line.saturating_add(1);
        } else if want != 0 {
            e.on_line = 0;
        }
        if e.side != 0 && e.on_line >= ON_LINE {
            if e.len > 0 {
                let len = e.len as i32;
                let mean = (2 * e.sum + e.side as i32 * len) / (2 * len);
                let excess = e.steered as i32 - mean;
                self.heading_owed =
                    (self.heading_owed as i32 - excess).clamp(-OWED_MOST, OWED_MOST) as i8;
            }
            *e = Episode::default();
        }
        // Steering to one side: an episode begins (again, once the mouse
        // has crossed to the other side).
        if held >= DEBOUNCE && want != 0 && want != self.episode.side {
            self.episode = Episode {
                side: want,
                at: self.odometer,
                ..Episode::default()
            };
        }
    }

    /// One posture correction: steers left (`want` < 0) or right by one
    /// step fewer on that side's motor. False if the motor cannot take it
    /// now.
    fn steer(&mut self, want: i8) -> bool {
        let motor = if want < 0 { Motor::Left } else { Motor::Right };
        let m = motor as usize;
        // The thesis skips a whole step. A skipped pulse jolts the rotor
        // and moves the body less than the step it drops, so the step is
        // dropped smoothly: eight intervals each 1/8 longer, one step
        // fewer, only while cruising (so that the leg still ends on time
        // and both wheels start their next legs together). Faster than the
        // search speed it is dropped in two halves where both fit.
        let counts = self.drives[m].counts_now(self.table_of(m));
        let apart = if counts < self.cfg.timer_hz / self.cfg.search_speed {
            self.cfg.yaw_half_period_steps(counts)
        } else {
            0
        };
        // With `fast_ramp_corrections` also while a fast run's straight
        // accelerates, so that it may sprint without a cruise
        // (docs/physics.md, "Corrections on the ramp"), and so on a
        // sprinting search's straights to the edge, which never cruise
        // (not on its turns' lead-ins, which brake from a lone turn's
        // speed to a staircase's: corrected there, the mms flood-fill
        // mouse's staircases drifted 25 mm and it read walls that are not
        // there).
        let ramps = if self.fast_table {
            self.cfg.fast_ramp_corrections
        } else {
            self.cfg.search_sprint_speed > 0
                && self.current[m].is_some_and(|s| s.is(Straight::ToEdge))
        };
        // In a fast run, not while one motor has begun the next segment:
        // the correction would be counted against the straight begun, and
        // its count then cleared as the other motor begins it too (with
        // `STEER_MOST` at 5 a straight of `fast`'s took a sixth so).
        if self.fast_table && !self.queue.paired() {
            return false;
        }
        let d = &mut self.drives[m];
        let done = if apart > 0 && d.may_lag(apart as u32 + 8, ramps) {
            d.lag_shaped(apart)
        } else {
            d.may_lag(8, ramps) && d.lag()
        };
        if done {
            d.set_remaining(d.remaining() - 1);
            self.since_correction = 0;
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
        done
    }

    /// On a straight to a cell edge, a side sensor that starts or stops
    /// seeing a wall is at a post's face, and on it or a turn's lead-in a
    /// front sensor that first reports its edge level ([`FRONT_EDGE`], in
    /// fast runs [`FRONT_EDGE_FAST`]) is a known distance
    /// from the wall: the distance to the next cell edge is then known.
    /// Once the change is confirmed (`confirm_pending`), the legs'
    /// remaining steps are set to it (within 15 mm, and within
    /// [`AGREE_UM`] of a fix just before), less the steps made meanwhile.
    pub(super) fn align_on_wall_edges(&mut self) {
        let mut changed = [false; 3];
        for (k, &i) in [0, 2, 4].iter().enumerate() {
            let change = self.state_of(&self.previous, i) != self.state_of(&self.levels, i);
            // Only a change from a state that had held counts: a sensor
            // coming back from a dropout is not at a post.
            changed[k] = change && self.held[k] >= hold(i);
            if change && k != 1 {
                self.wall_end[k / 2] = (changed[k] && !self.state_of(&self.levels, i), 0);
            }
            self.held[k] = if change {
                1
            } else {
                self.held[k].saturating_add(1)
            };
        }
        if !self.both(|s| s.at_speed()) {
            return;
        }
        self.measure_heading(changed);
        // A post's face fixes the edge a straight ends at: the lead-in of
        // a turn begins at an edge the side sensors have passed (what they
        // see change on it is the turn cell's walls, a wall at the edge of
        // their range flickering), and a brake ends at none.
        let to_edge = self.both(|s| s.is(Straight::ToEdge));
        for (k, i) in [(0, 0), (2, 4)] {
            if changed[k] && to_edge {
                let edge = if self.state_of(&self.levels, i) {
                    self.cfg.edge_at_wall_start_um
                } else {
                    self.cfg.edge_at_wall_end_um
                };
                self.watch(i, edge, false);
            }
        }
        // The front sensor's report of the edge distance fixes that edge
        // once, on the straight to it (before the decision or after, for
        // a mouse late to it), or on the lead-in of a turn after it when a
        // mouse later still first sees it there. Once seen on the
        // straight, a later report (the level hidden by a dropout and
        // seen again) is not at that distance.
        let front = self.state_of(&self.levels, 2);
        let seen = self.edge_seen >= 2 * DEBOUNCE;
        let fixes =
            self.both(|s| s.is(Straight::ToEdge)) || self.both(|s| s.is(Straight::LeadIn)) && !seen;
        if changed[1] && front && fixes && !self.front_fixed {
            self.watch(2, self.front_edge().1, false);
        }
        // Seen where it would be for a mouse on time, and for more than a
        // flicker (whether it held or not, as dropouts break it), the
        // level seen again on the lead-in is not at its distance.
        if front && self.both(|s| s.is(Straight::ToEdge)) {
            let near_nm = (self.front_edge().1 as u64 + 5_000) * 1000;
            if self.drives[0].remaining() as u64 * self.cfg.step_nm as u64 <= near_nm {
                self.edge_seen = self.edge_seen.saturating_add(1);
            }
        }
    }

    /// Both side sensors passing the same post line measure the heading:
    /// the line across the corridor through both sensors meets the two
    /// walls `W·tan θ` apart along them (W the corridor's width between
    /// the walls' faces, whatever the mouse's offset), so the face the
    /// left sensor reaches that much later than the right one says the
    /// mouse points θ to the left. Each face counts once it has held as
    /// long as a position fix needs; the heading is paid back in posture
    /// corrections (one step of difference between the wheels turns the
    /// mouse by step/track).
    fn measure_heading(&mut self, changed: [bool; 3]) {
        for (side, k, i) in [(0, 0, 0), (1, 2, 4)] {
            let sees = self.state_of(&self.levels, i);
            if changed[k] {
                self.faces[side] = Some((sees, self.odometer));
            } else if self.faces[side].is_some_and(|(s, _)| s != sees) {
                // It went back (a dropout, a glint): it was no face.
                self.faces[side] = None;
            }
        }
        let (Some((l_sees, l_at)), Some((r_sees, r_at))) = (self.faces[0], self.faces[1]) else {
            return;
        };
        if self.held[0] < hold(0) || self.held[2] < hold(4) {
            return;
        }
        self.faces = [None; 2];
        let step = self.cfg.step_nm as i64;
        // A post's near face starts a wall, its far face (a wall's
        // thickness on) ends one.
        let wall_nm = (self.cfg.edge_at_wall_start_um - self.cfg.edge_at_wall_end_um) as i64 * 1000;
        let face = |sees: bool| if sees { 0 } else { wall_nm };
        // Left later than right: pointing left.
        let apart_nm = l_at.wrapping_sub(r_at) as i32 as i64 * step - face(l_sees) + face(r_sees);
        let width_nm = self.cfg.cell_mm as i64 * 1_000_000 - wall_nm;
        // Beyond about 5° it is not one post line.
        if apart_nm.abs() * 12 > width_nm {
            return;
        }
        // Corrections = θ / (step/track) = apart·track / (W·step).
        let track_nm = self.cfg.track_um as i64 * 1000;
        let owed = apart_nm * track_nm / width_nm;
        let most = OWED_MOST as i64;
        self.heading_owed = ((owed + owed.signum() * step / 2) / step).clamp(-most, most) as i8;
        self.episode = Episode::default();
    }

    /// What a sensor's code says for alignment: a wall seen (side
    /// sensors), this run's edge level (front).
    pub(super) fn state_of(&self, codes: &[u8; SENSORS], sensor: usize) -> bool {
        if sensor == 2 {
            codes[2] & self.front_edge().0 != 0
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
            missed: 0,
            stop,
        });
    }

    /// Counts a pending change's samples, drops it when its sensor no
    /// longer agrees or its straight has ended, and applies it once it has
    /// held for [`DEBOUNCE`] samples (a side sensor's for twice that; the
    /// front's edge level once [`EDGE_READS`] of its reads saw it).
    pub(super) fn confirm_pending(&mut self) {
        let Some(mut p) = self.pending else { return };
        if p.sensor == 2 && !p.stop {
            // The front's edge level is read every other period, and a
            // read may be lost: a reading that missed it is not the wall
            // going away. The edge is confirmed by the next read that
            // sees it, from the first report, and dropped after
            // EDGE_READS that miss it (or with the straight). Dropped at
            // the first miss, the edge was next taken where two lost
            // reads in a row had re-armed it: at 20 % dropouts up to
            // 11 mm late (`uk1991f`).
            if !self.both(|s| s.at_speed()) {
                self.pending = None;
                return;
            }
            let edge = self.front_edge().0;
            if self.fired_before[2] & edge != 0 {
                if self.read[2] & edge != 0 {
                    p.held += 1;
                } else {
                    p.missed += 1;
                }
            }
            self.pending = None;
            if p.held >= EDGE_READS {
                self.apply_fix(p);
            } else if p.missed < EDGE_READS {
                self.pending = Some(p);
            }
            return;
        }
        let holds = if p.stop {
            self.levels[2] & FRONT_NEAR != 0 && self.both(|s| s.is(Straight::Stop))
        } else {
            self.both(|s| s.at_speed()) && self.state_of(&self.levels, p.sensor) == p.state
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
        if p.held < hold(p.sensor) {
            self.pending = Some(p);
            return;
        }
        self.pending = None;
        self.apply_fix(p);
    }

    /// Sets the legs' remaining steps from a confirmed change.
    fn apply_fix(&mut self, p: Pending) {
        let step = self.cfg.step_nm as i64;
        let moved = self.odometer.wrapping_sub(p.odometer) as i64 * step;
        let left_now = p.distance_um as i64 * 1000 - moved;
        if p.stop {
            // Within STOP_FIX_MOST_UM of where the odometer puts the
            // stop: a front receiver stuck on, or a glint, reads the near
            // level at once, and taken, it stopped the mouse 59 mm short
            // of the centre it then turned about in, lost.
            let left_nm = self.drives[0].remaining() as i64 * step;
            if (left_now - left_nm).abs() > STOP_FIX_MOST_UM * 1000 {
                return;
            }
            let left = ((left_now.max(0) + step / 2) / step).max(1) as u32;
            for d in &mut self.drives {
                d.set_remaining(left);
            }
            return;
        }
        let cell_nm = self.cfg.cell_mm as i64 * 1_000_000;
        let left_nm = self.drives[0].remaining() as i64 * step;
        let lead_in = self.current[0]
            .filter(|s| s.is(Straight::LeadIn) && p.sensor == 2)
            .map(|s| s.legs[0].steps);
        let (to_edge, most) = match (lead_in, left_nm % cell_nm) {
            // On a lead-in the edge is behind: the mouse is late by what
            // it has driven of it and the level's distance, up to the
            // whole lead-in and a little more.
            (Some(steps), _) => (
                left_nm - steps as i64 * step,
                (steps as i64 * step) + p.distance_um as i64 * 1000 + 5_000_000,
            ),
            (None, 0) => (cell_nm, FIX_MOST_UM * 1000),
            (None, r) => (r, FIX_MOST_UM * 1000),
        };
        let error = left_now - to_edge;
        if left_now <= 0 || error.abs() > most || left_nm + error < 0 {
            return;
        }
        // A fix within half a cell of the last one on this straight moves
        // the edge by at most AGREE_UM: the two faces of a post, and a post
        // and the front wall, agree that well, where a wall at the edge of
        // a receiver's range flickering between seen and not does not.
        let half_cell = self.cfg.cell_mm as i64 * 500_000 / step;
        if self
            .fixed_at
            .is_some_and(|at| (self.odometer.wrapping_sub(at) as i64) < half_cell)
            && error.abs() > AGREE_UM * 1000
        {
            return;
        }
        self.fixed_at = Some(self.odometer);
        let shift = (error + error.signum() * step / 2) / step;
        self.front_fixed |= p.sensor == 2;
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
        if self.aligned || self.levels[2] & FRONT_NEAR == 0 || !self.both(|s| s.is(Straight::Stop))
        {
            return;
        }
        self.aligned = true;
        self.watch(2, self.cfg.align_um, true);
    }
}
