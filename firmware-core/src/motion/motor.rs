//! One stepper motor's drive: legs of steps whose timer counts come from the
//! acceleration table, advanced by the motor's timer interrupt.

use super::accel::AccelTable;

/// The two drive motors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motor {
    /// The left wheel's motor.
    Left = 0,
    /// The right wheel's motor.
    Right = 1,
}

/// How a leg's step rate evolves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Profile {
    /// Along the table: accelerate toward index `top`, and decelerate in
    /// time to end the leg at index `end` (one index per step, both ways).
    Ramp {
        /// Cruise index.
        top: u16,
        /// Index of the leg's last step.
        end: u16,
    },
    /// A clothoid turn's wheel: along the table toward index `peak` (up
    /// for the outer wheel, down for the inner), one index a step; there
    /// at `count` timer counts a step (the exact speed the turn's radius
    /// needs, between two of the table's); and back in time to end the
    /// leg at index `end`.
    Turn {
        /// Index the wheel ramps to.
        peak: u16,
        /// Index of the leg's last step.
        end: u16,
        /// Timer counts of a step at the peak.
        count: u32,
    },
    /// Hold the entry index with the counts scaled: the inner wheel of the
    /// thesis' continuous turn. Over the first and last `ramp` steps the
    /// scale moves linearly between 1 and `num / den` (the wheels' speeds
    /// change smoothly); in between the inner wheel runs at `den / num` of
    /// the outer's speed.
    Scaled {
        /// Numerator of the full count scale.
        num: u16,
        /// Denominator of the full count scale.
        den: u16,
        /// Steps of the scale's ramp at each end (at least 1).
        ramp: u16,
    },
}

impl Profile {
    /// Whether a leg of this profile is timed on the turn's table (a
    /// clothoid turn's wheel) rather than the run's.
    pub fn on_turn_table(&self) -> bool {
        matches!(self, Profile::Turn { .. })
    }
}

/// A run of steps in one direction under one profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Leg {
    /// Steps to issue.
    pub steps: u32,
    /// Wheel turning forward.
    pub forward: bool,
    /// Speed profile.
    pub profile: Profile,
}

/// What one timer match did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Tick {
    /// The step pulse issued (direction), None without a leg.
    pub pulse: Option<bool>,
    /// Whether this was the leg's last step.
    pub leg_done: bool,
}

/// Second halves of shaped corrections a drive can have pending.
const ECHOES: usize = 4;

/// The drive state of one motor.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Drive {
    index: u16,
    moving: bool,
    leg: Option<Leg>,
    remaining: u32,
    /// Intervals still to be made 1/8 longer.
    stretch: u8,
    /// Steps until each pending second half of a shaped lag begins (0:
    /// none).
    echoes: [u16; ECHOES],
    /// The leg is a clothoid turn's: its indices are on the turn's table.
    turning: bool,
    /// The run's table index a clothoid turn was entered at: the leg
    /// after it resumes that speed.
    resume: u16,
}

impl Drive {
    /// Starts `leg` and returns the timer count to the first step (`table`
    /// is the turn's for a clothoid turn's leg, else the run's). A turn's
    /// leg starts from its entry index on the turn's table, and the leg
    /// after it from the run's index it was entered at (`hold` if it was
    /// entered from rest).
    pub fn begin(&mut self, leg: Leg, table: &AccelTable, hold: u16) -> u32 {
        self.leg = Some(leg);
        self.remaining = leg.steps;
        let turning = leg.profile.on_turn_table();
        if turning && !self.turning {
            self.resume = if self.moving { self.index } else { hold };
        }
        if let Profile::Turn { end, .. } = leg.profile
            && self.moving
        {
            self.index = end;
        } else if self.turning {
            self.index = self.resume;
        }
        self.turning = turning;
        if let Profile::Scaled { .. } = leg.profile {
            // The inner wheel of a turn runs at its share of the turn
            // speed, whatever speed the straight before it ended at.
            self.index = hold;
        } else if self.moving
            && self.index <= hold
            && matches!(leg.profile, Profile::Ramp { top, end } if top == end && top == hold)
        {
            // So does the outer wheel: both start the turn together (from
            // rest every leg ramps up from the table's first step).
            self.index = hold;
        } else if self.moving {
            self.index = self.next_index(leg, leg.steps);
        }
        self.counts(table)
    }

    /// Steps the current leg needs to slow to its end speed.
    pub fn braking_steps(&self) -> u32 {
        match self.leg.map(|l| l.profile) {
            Some(Profile::Ramp { end, .. }) => self.index.saturating_sub(end) as u32,
            _ => 0,
        }
    }

    /// Steps left in the current leg.
    pub fn remaining(&self) -> u32 {
        self.remaining
    }

    /// Whether the current (or last) leg is a clothoid turn's, timed on
    /// the turn's table.
    pub fn turning(&self) -> bool {
        self.turning
    }

    /// Whether the motor has stepped since it last came to rest.
    pub fn moving(&self) -> bool {
        self.moving
    }

    /// The current leg, if any.
    pub fn leg(&self) -> Option<Leg> {
        self.leg
    }

    /// Sets the steps left in the current leg (front-wall alignment).
    pub fn set_remaining(&mut self, steps: u32) {
        if self.leg.is_some() {
            self.remaining = steps.max(1);
        }
    }

    /// Falls a step behind gently: each of the next 8 intervals is 1/8
    /// longer (a skipped pulse jolts the rotor, and moves the body less
    /// than the step it drops). False if a correction is pending.
    pub fn lag(&mut self) -> bool {
        let fresh = self.stretch == 0 && self.leg.is_some();
        if fresh {
            self.stretch = 8;
        }
        fresh
    }

    /// Falls a step behind in two halves `apart` steps apart: the next 4
    /// intervals are 1/8 longer, and the 4 from `apart` steps on. With
    /// `apart` half the period the body rings at on its tyres and motors,
    /// the second half cancels the ringing the first starts (two-impulse,
    /// zero-vibration input shaping). Corrections may overlap; false if
    /// one is being stretched or none more can be pending.
    pub fn lag_shaped(&mut self, apart: u16) -> bool {
        let free = self.echoes.iter().position(|&e| e == 0);
        let fresh = self.stretch == 0 && self.leg.is_some();
        let Some(free) = free.filter(|_| fresh) else {
            return false;
        };
        self.stretch = 4;
        // Counted down from the first half's first interval.
        self.echoes[free] = apart.saturating_add(1);
        true
    }

    /// Whether the leg cruises at its top index with more than `margin`
    /// steps before it must slow down.
    pub fn cruising(&self, margin: u32) -> bool {
        match self.leg.map(|l| l.profile) {
            Some(Profile::Ramp { top, end }) => {
                self.index == top && self.remaining > margin + top.saturating_sub(end) as u32
            }
            _ => false,
        }
    }

    /// Whether a lag may begin: cruising with more than `margin` steps
    /// before it must slow down, or with `ramps` also still accelerating
    /// toward its top with that margin before it must brake.
    pub fn may_lag(&self, margin: u32, ramps: bool) -> bool {
        match self.leg.map(|l| l.profile) {
            Some(Profile::Ramp { top, end }) if ramps => {
                // Done before the brake begins (at the leg's peak).
                let peak = self.peak(top, end);
                self.remaining > margin + peak.saturating_sub(end as u32)
            }
            _ => self.cruising(margin),
        }
    }

    /// The index a ramp leg toward `top`, ending at `end`, reaches from
    /// here: up one index a step, then down to `end` over what is left
    /// (`(i + k) + (i + k − end) ≤ remaining + i`, the same at every step
    /// of the climb).
    fn peak(&self, top: u16, end: u16) -> u32 {
        let i = self.index as u32;
        ((self.remaining + i + end as u32) / 2).clamp(i, top.max(self.index) as u32)
    }

    /// Drops a pending lag.
    pub fn cancel_correction(&mut self) {
        self.stretch = 0;
        self.echoes = [0; ECHOES];
    }

    /// The timer count of the current speed (unscaled).
    pub fn counts_now(&self, table: &AccelTable) -> u32 {
        table.count(self.index)
    }

    /// Comes to rest: the next leg starts from the table's first step.
    pub fn halt(&mut self) {
        *self = Drive::default();
    }

    /// The timer match: issues the step and prepares the next one. Returns
    /// the tick and, if the leg goes on, the count to its next step.
    pub fn tick(&mut self, table: &AccelTable) -> (Tick, Option<u32>) {
        let Some(leg) = self.leg else {
            return (
                Tick {
                    pulse: None,
                    leg_done: false,
                },
                None,
            );
        };
        let pulse = Some(leg.forward);
        self.remaining = self.remaining.saturating_sub(1);
        self.moving = true;
        if self.remaining == 0 {
            self.leg = None;
            // A leg that ends on the table's first step ends at rest: the
            // next starts from it (a pivot's wheels, a stop's).
            if matches!(leg.profile, Profile::Ramp { end: 0, .. }) && self.index == 0 {
                self.moving = false;
            }
            return (
                Tick {
                    pulse,
                    leg_done: true,
                },
                None,
            );
        }
        self.index = self.next_index(leg, self.remaining);
        let counts = self.counts(table);
        (
            Tick {
                pulse,
                leg_done: false,
            },
            Some(counts),
        )
    }

    /// The index of the next step when `left` steps remain (including it):
    /// the fastest of one index down, the same or one up that stays under
    /// `top` and can still ramp down to `end` over the steps after it.
    fn next_index(&self, leg: Leg, left: u32) -> u16 {
        match leg.profile {
            Profile::Scaled { .. } => self.index,
            Profile::Turn { peak, end, .. } if peak < end => {
                // Down first: the slowest of one index down, the same or
                // one up that can still climb back to `end` in time.
                let i = self.index;
                let fits = |j: u16| j >= peak && ((end - j.min(end)) as u32) < left;
                if i > 0 && fits(i - 1) {
                    i - 1
                } else if fits(i) {
                    i
                } else {
                    i + 1
                }
            }
            Profile::Turn { peak, end, .. } => Self::ramp_index(self.index, peak, end, left),
            Profile::Ramp { top, end } => Self::ramp_index(self.index, top, end, left),
        }
    }

    /// The fastest of one index down from `i`, the same or one up that
    /// stays under `top` and can still ramp down to `end` over the `left`
    /// steps after it.
    fn ramp_index(i: u16, top: u16, end: u16, left: u32) -> u16 {
        let fits = |j: u16| j <= top && (j.saturating_sub(end) as u32) < left;
        if fits(i + 1) {
            i + 1
        } else if fits(i) {
            i
        } else {
            i.saturating_sub(1)
        }
    }

    fn counts(&mut self, table: &AccelTable) -> u32 {
        let mut c = table.count(self.index) as u64;
        if let Some(Profile::Turn { peak, count, .. }) = self.leg.map(|l| l.profile)
            && self.index == peak
        {
            c = count as u64;
        }
        if let Some(leg) = self.leg
            && let Profile::Scaled { num, den, ramp } = leg.profile
        {
            // Step k (1-based) of the leg is the one this count times.
            let k = (leg.steps - self.remaining + 1) as u64;
            let (num, den, ramp) = (num as u64, den.max(1) as u64, ramp.max(1) as u64);
            let edge = k.min(leg.steps as u64 + 1 - k).min(ramp);
            c = c * (den * ramp + (num.saturating_sub(den)) * edge) / (den * ramp);
        }
        for e in self.echoes.iter_mut().filter(|e| **e > 0) {
            *e -= 1;
            if *e == 0 {
                self.stretch += 4;
            }
        }
        if self.stretch > 0 {
            self.stretch -= 1;
            c += self.lagged_step(table).unwrap_or(c) / 8;
        }
        c.min(u32::MAX as u64) as u32
    }

    /// On a ramp leg, the count of the step a lag takes out of it: the
    /// leg's fastest from here (its peak while it accelerates, where the
    /// leg one step shorter differs; its current step while it cruises or
    /// brakes). Eight intervals each an eighth of it longer keep the leg
    /// ending when its twin does.
    fn lagged_step(&self, table: &AccelTable) -> Option<u64> {
        let Some(Profile::Ramp { top, end }) = self.leg.map(|l| l.profile) else {
            return None;
        };
        Some(table.count(self.peak(top, end) as u16) as u64)
    }
}

/// One motor's timer counts for legs in turn, as its timer interrupt
/// would time them: what host-side checks drive a simulated motor with
/// (`mousetwin validate` times its turns with the firmware's own).
pub struct Counts<'t> {
    drive: Drive,
    tables: [&'t AccelTable; 2],
    hold: u16,
}

impl<'t> Counts<'t> {
    /// A motor at rest on the run's `table` (and `turn_table` for
    /// clothoid turns), whose turns are entered at index `hold`.
    fn new(table: &'t AccelTable, turn_table: &'t AccelTable, hold: u16) -> Counts<'t> {
        Counts {
            drive: Drive::default(),
            tables: [table, turn_table],
            hold,
        }
    }

    /// A motor already stepping at index `entry` of the run's `table`, as
    /// at the end of a straight that ended there (a turn entered at that
    /// speed); `turn_table` times clothoid turns' legs.
    pub fn at_speed(table: &'t AccelTable, turn_table: &'t AccelTable, entry: u16) -> Counts<'t> {
        let mut counts = Counts::new(table, turn_table, entry);
        let straight = Leg {
            steps: entry as u32 + 1,
            forward: true,
            profile: Profile::Ramp {
                top: entry,
                end: entry,
            },
        };
        counts.leg(straight).for_each(drop);
        counts
    }

    /// The counts of `leg`'s steps, each from the step before it (the
    /// first from the previous leg's last step, or from rest).
    pub fn leg(&mut self, leg: Leg) -> impl Iterator<Item = u32> + '_ {
        let table = self.tables[leg.profile.on_turn_table() as usize];
        let mut next = Some(self.drive.begin(leg, table, self.hold));
        core::iter::from_fn(move || {
            let c = next?;
            next = self.drive.tick(table).1;
            Some(c)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ramp_leg_accelerates_cruises_and_stops_on_the_slowest_step() {
        let table = AccelTable::new(50_000_000, 1000);
        let mut d = Drive::default();
        let leg = Leg {
            steps: 300,
            forward: true,
            profile: Profile::Ramp { top: 100, end: 0 },
        };
        let mut counts = [0u32; 300];
        counts[0] = d.begin(leg, &table, 0);
        let mut n = 1;
        loop {
            let (tick, next) = d.tick(&table);
            assert_eq!(tick.pulse, Some(true));
            match next {
                Some(c) => {
                    counts[n] = c;
                    n += 1;
                }
                None => break,
            }
        }
        assert_eq!(n, 300);
        assert_eq!(counts[0], table.count(0));
        assert_eq!(counts[100], table.count(100));
        assert_eq!(counts[150], table.count(100));
        // The last step is the ramp's first count again: ended at rest.
        assert_eq!(counts[299], table.count(0));
        for w in counts[..101].windows(2) {
            assert!(w[1] < w[0]);
        }
    }

    #[test]
    fn a_cruise_leg_from_rest_ramps_up_and_one_at_speed_holds_its_speed() {
        let table = AccelTable::new(50_000_000, 3000);
        let cruise = Leg {
            steps: 200,
            forward: true,
            profile: Profile::Ramp { top: 100, end: 100 },
        };
        // From rest: the first step is the table's first, however fast
        // the leg's cruise (a step to 760 steps/s from rest spins the
        // wheel).
        let mut d = Drive::default();
        assert_eq!(d.begin(cruise, &table, 100), table.count(0));
        // Already moving (a turn's outer wheel after its lead-in): it
        // starts at the speed it holds.
        for _ in 0..150 {
            d.tick(&table);
        }
        assert_eq!(d.begin(cruise, &table, 100), table.count(100));
    }

    #[test]
    fn a_leg_after_one_that_ended_at_rest_ramps_up_from_rest() {
        // A pivot's wheel ends on the table's first step, at rest; the
        // straight out of the dead end after it ramps up again. Begun at
        // its cruise speed, at 450 steps/s it slid the tyres 11 mm and
        // turned the mouse 2° (docs/physics.md, "A faster search").
        let table = AccelTable::new(50_000_000, 4370);
        let mut d = Drive::default();
        let pivot = Leg {
            steps: 40,
            forward: false,
            profile: Profile::Ramp { top: 10, end: 0 },
        };
        d.begin(pivot, &table, 20);
        while d.tick(&table).1.is_some() {}
        assert!(!d.moving());
        let out = Leg {
            steps: 100,
            forward: true,
            profile: Profile::Ramp { top: 20, end: 20 },
        };
        assert_eq!(d.begin(out, &table, 20), table.count(0));
    }

    #[test]
    fn a_leg_slower_than_the_one_before_it_ramps_down_to_its_speed() {
        // The search's lead-in into a turn, from its straights' speed
        // down to its turns': one index a step, not in one jump.
        let table = AccelTable::new(50_000_000, 4370);
        let mut d = Drive::default();
        let straight = Leg {
            steps: 200,
            forward: true,
            profile: Profile::Ramp { top: 18, end: 18 },
        };
        d.begin(straight, &table, 10);
        while d.tick(&table).1.is_some() {}
        let lead_in = Leg {
            steps: 32,
            forward: true,
            profile: Profile::Ramp { top: 10, end: 10 },
        };
        assert_eq!(d.begin(lead_in, &table, 10), table.count(17));
        let counts: [u32; 9] = core::array::from_fn(|_| d.tick(&table).1.unwrap());
        assert_eq!(counts[0], table.count(16));
        assert_eq!(counts[6], table.count(10));
        assert_eq!(counts[8], table.count(10));
    }

    #[test]
    fn the_leg_after_a_clothoid_turn_resumes_the_speed_the_turn_was_entered_at() {
        // A staircase's turn entered at index 40 of the run's table, the
        // run's other turns at 50 (`hold`): the lead-out goes on at 40.
        let (table, turn_table) = (
            AccelTable::new(50_000_000, 4370),
            AccelTable::new(50_000_000, 2000),
        );
        let mut d = Drive::default();
        let lead_in = Leg {
            steps: 100,
            forward: true,
            profile: Profile::Ramp { top: 40, end: 40 },
        };
        d.begin(lead_in, &table, 50);
        while d.tick(&table).1.is_some() {}
        let arc = Leg {
            steps: 60,
            forward: true,
            profile: Profile::Turn {
                peak: 30,
                end: 20,
                count: turn_table.count(30),
            },
        };
        d.begin(arc, &turn_table, 50);
        while d.tick(&turn_table).1.is_some() {}
        let lead_out = Leg {
            steps: 100,
            forward: true,
            profile: Profile::Ramp { top: 40, end: 40 },
        };
        assert_eq!(d.begin(lead_out, &table, 50), table.count(40));
    }

    #[test]
    fn a_lag_on_the_way_up_ends_its_leg_when_the_unlagged_twin_does() {
        // Two wheels on the same straight from rest, up toward index 200
        // and down to 0 over 300 steps: a triangle peaking near index 150.
        // One lags a step 20 steps in, while it accelerates (the posture's
        // step, taken off its leg): it must end with the other, or the
        // wheels start their next legs apart.
        let table = AccelTable::new(50_000_000, 4370);
        let leg = Leg {
            steps: 300,
            forward: true,
            profile: Profile::Ramp { top: 200, end: 0 },
        };
        let total = |lag_at: Option<u32>| {
            let mut d = Drive::default();
            let mut t = d.begin(leg, &table, 0) as u64;
            let mut step = 0;
            while let (_, Some(c)) = d.tick(&table) {
                step += 1;
                if Some(step) == lag_at {
                    assert!(d.may_lag(8, true) && !d.may_lag(8, false));
                    assert!(d.lag());
                    d.set_remaining(d.remaining() - 1);
                }
                t += c as u64;
            }
            t
        };
        let (twin, lagged) = (total(None), total(Some(20)));
        // The interval at the peak, which the shorter leg leaves out.
        let peak = table.count(150) as u64;
        let off = lagged.abs_diff(twin);
        assert!(off < peak / 20, "{off} counts apart, a peak step is {peak}");
        // Stretched by 1/8 of its own (longer) intervals, as a cruise's
        // lag is, it would end a step at index 20 less one at the peak late.
        assert!(table.count(20) as u64 - peak > 20 * off);
    }

    /// The counts of the next `N` steps of a drive cruising at `count`,
    /// as multiples of 1/8 of it beyond it.
    fn eighths_late<const N: usize>(d: &mut Drive, table: &AccelTable, count: u32) -> [u32; N] {
        core::array::from_fn(|_| (d.tick(table).1.unwrap() - count) / (count / 8))
    }

    fn cruising(table: &AccelTable) -> (Drive, u32) {
        let mut d = Drive::default();
        let top = 50;
        d.begin(
            Leg {
                steps: 400,
                forward: true,
                profile: Profile::Ramp { top, end: 0 },
            },
            table,
            0,
        );
        for _ in 0..top {
            d.tick(table);
        }
        assert!(d.cruising(100));
        (d, table.count(top))
    }

    #[test]
    fn a_lag_stretches_eight_intervals_and_a_shaped_one_two_halves_apart() {
        let table = AccelTable::new(50_000_000, 4000);
        let (mut d, c) = cruising(&table);
        assert!(d.lag());
        assert!(!d.lag_shaped(10), "one correction at a time is stretched");
        assert_eq!(
            eighths_late::<10>(&mut d, &table, c),
            [1, 1, 1, 1, 1, 1, 1, 1, 0, 0]
        );

        let (mut d, c) = cruising(&table);
        assert!(d.lag_shaped(10));
        let late = eighths_late::<16>(&mut d, &table, c);
        assert_eq!(late, [1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 0, 0]);
        // Either way the whole correction is one interval.
        assert_eq!(late.iter().sum::<u32>(), 8);
    }

    #[test]
    fn shaped_corrections_overlap_and_their_halves_add_up() {
        let table = AccelTable::new(50_000_000, 4000);
        let (mut d, c) = cruising(&table);
        assert!(d.lag_shaped(10));
        eighths_late::<6>(&mut d, &table, c);
        // Six steps on, a second one starts while the first's second half
        // is pending: its first half runs straight into that one, and its
        // own second half follows ten steps after it began.
        assert!(d.lag_shaped(10));
        let late = eighths_late::<16>(&mut d, &table, c);
        assert_eq!(late, [1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 1, 1, 1, 1, 0, 0]);
        // No more than four can be pending; cancelling drops them.
        let (mut d, c) = cruising(&table);
        for _ in 0..ECHOES {
            assert!(d.lag_shaped(40));
            eighths_late::<4>(&mut d, &table, c);
        }
        assert!(!d.lag_shaped(40));
        d.cancel_correction();
        assert_eq!(eighths_late::<50>(&mut d, &table, c).iter().sum::<u32>(), 0);
    }
}
