//! mms's scorekeeping, as its source keeps it (`src/Stats.cpp` of
//! mackorone/mms at commit 64b42d6, and the calls in `src/Window.cpp` at
//! commit 9ec759a).
//!
//! The values are `float`s and `getStat` answers with the text the Stats
//! tab shows (Qt's `QString::number`, six significant digits), so the
//! replies are mms's to the digit. Two things differ from mms's README:
//! since mms moves in half-steps, `moveForward N` adds 2N to the distance
//! (its effective distance is 2N/2 + 1 when 2N > 2), and the distance is
//! what was asked for, even when the move crashed part of the way.

use super::protocol::Stat;

/// The effective-distance penalty of a run after `ackReset`.
const RESET_PENALTY: f32 = 15.0;

/// The score of a mouse that never reached the goal.
const UNSOLVED_SCORE: f64 = 2000.0;

/// mms's statistics for one mouse run.
#[derive(Clone, Debug)]
pub struct Stats {
    values: [f32; 10],
    texts: [String; 10],
    started_run: bool,
    solved: bool,
    penalty: f32,
    /// Start-to-goal runs finished (mms's `finishRun` from a started run).
    pub runs_finished: u32,
}

impl Default for Stats {
    fn default() -> Self {
        Stats::new()
    }
}

impl Stats {
    /// The statistics at the start of a run (mms's `resetAll`).
    pub fn new() -> Stats {
        let mut s = Stats {
            values: [0.0; 10],
            texts: Default::default(),
            started_run: false,
            solved: false,
            penalty: 0.0,
            runs_finished: 0,
        };
        for stat in Stat::ALL {
            match stat {
                Stat::BestRunTurns => s.values[stat as usize] = f32::MAX,
                Stat::BestRunDistance | Stat::BestRunEffectiveDistance | Stat::Score => {}
                _ => s.set(stat, 0.0),
            }
        }
        s.update_score();
        s
    }

    /// `getStat`'s reply: the shown text (integers as integers), or `-1`
    /// when nothing is shown yet.
    pub fn reply(&self, stat: Stat) -> String {
        let text = &self.texts[stat as usize];
        let shown = if stat.is_integer() {
            text.parse::<i32>().map(|n| n.to_string()).ok()
        } else {
            Some(text.clone()).filter(|t| !t.is_empty())
        };
        shown.unwrap_or_else(|| "-1".into())
    }

    /// Whether a start-to-goal run was finished.
    pub fn solved(&self) -> bool {
        self.solved
    }

    /// A move forward of `half_steps` that starts in the start cell
    /// (`from_start`): a new run begins there.
    pub fn moved(&mut self, half_steps: i32, from_start: bool) {
        if from_start {
            self.start_run();
        }
        let d = half_steps as f32;
        let effective = if half_steps > 2 {
            (half_steps as f64 / 2.0 + 1.0) as f32
        } else {
            d
        };
        self.add(Stat::TotalDistance, d);
        self.add(Stat::TotalEffectiveDistance, effective);
        if self.started_run {
            self.add(Stat::CurrentRunDistance, d);
            self.add(Stat::CurrentRunEffectiveDistance, effective);
        }
        self.update_score();
    }

    /// A turn (45° or 90°: mms counts each as one).
    pub fn turned(&mut self) {
        self.add(Stat::TotalTurns, 1.0);
        if self.started_run {
            self.add(Stat::CurrentRunTurns, 1.0);
        }
        self.update_score();
    }

    /// A movement ended with the mouse in a goal cell (`in_goal`) or in
    /// the start cell (`at_start`).
    pub fn movement_ended(&mut self, in_goal: bool, at_start: bool) {
        if in_goal {
            self.finish_run();
        } else if at_start {
            self.started_run = false;
            self.update_score();
        }
    }

    /// `ackReset`: the mouse back at the start, the next run penalised.
    pub fn reset(&mut self) {
        self.penalty = RESET_PENALTY;
        self.started_run = false;
        self.update_score();
    }

    fn start_run(&mut self) {
        for stat in [
            Stat::CurrentRunTurns,
            Stat::CurrentRunDistance,
            Stat::CurrentRunEffectiveDistance,
        ] {
            self.set(stat, 0.0);
            self.update_score();
        }
        self.add(Stat::CurrentRunEffectiveDistance, self.penalty);
        self.add(Stat::TotalEffectiveDistance, self.penalty);
        self.penalty = 0.0;
        self.started_run = true;
    }

    fn finish_run(&mut self) {
        if self.started_run {
            self.runs_finished += 1;
        }
        self.started_run = false;
        self.solved = true;
        let v = self.values;
        let at = |s: Stat| v[s as usize];
        let current = at(Stat::CurrentRunTurns) + at(Stat::CurrentRunEffectiveDistance);
        let best = at(Stat::BestRunTurns) + at(Stat::BestRunEffectiveDistance);
        if current < best {
            self.set(Stat::BestRunTurns, at(Stat::CurrentRunTurns));
            self.set(Stat::BestRunDistance, at(Stat::CurrentRunDistance));
            self.set(
                Stat::BestRunEffectiveDistance,
                at(Stat::CurrentRunEffectiveDistance),
            );
        }
        self.update_score();
    }

    fn add(&mut self, stat: Stat, by: f32) {
        self.set(stat, self.values[stat as usize] + by);
    }

    fn set(&mut self, stat: Stat, value: f32) {
        self.values[stat as usize] = value;
        self.texts[stat as usize] = qt_number(value as f64);
    }

    fn update_score(&mut self) {
        let v = |s: Stat| self.values[s as usize];
        let score = if self.solved {
            ((v(Stat::BestRunEffectiveDistance) + v(Stat::BestRunTurns)) as f64
                + 0.1 * (v(Stat::TotalEffectiveDistance) + v(Stat::TotalTurns)) as f64)
                as f32 as f64
        } else {
            UNSOLVED_SCORE
        };
        self.texts[Stat::Score as usize] = qt_number(score);
    }
}

/// Qt's `QString::number(double)`: C's `%g` at six significant digits
/// (trailing zeros dropped, an exponent of at least two digits).
pub fn qt_number(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return if v.is_nan() {
            "nan".into()
        } else {
            "inf".into()
        };
    }
    let sci = format!("{v:.5e}");
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if !(-4..6).contains(&exp) {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", trim_zeros(mantissa), exp.abs())
    } else {
        trim_zeros(&format!("{v:.*}", (5 - exp) as usize)).to_string()
    }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_as_qt_prints_them() {
        assert_eq!(qt_number(2000.0), "2000");
        assert_eq!(qt_number(2.5), "2.5");
        assert_eq!(qt_number(45.3f32 as f64), "45.3");
        assert_eq!(qt_number(1234567.0), "1.23457e+06");
        assert_eq!(qt_number(0.0001), "0.0001");
        assert_eq!(qt_number(0.00001), "1e-05");
    }

    #[test]
    fn a_run_to_the_goal_scores_as_mms_scores_it() {
        let mut s = Stats::new();
        assert_eq!(s.reply(Stat::Score), "2000");
        assert_eq!(s.reply(Stat::BestRunDistance), "-1");
        assert_eq!(s.reply(Stat::BestRunEffectiveDistance), "-1");
        // moveForward 3 from the start (6 half-steps, effective 4), a
        // turn, moveForward 1 (2, effective 2) into the goal.
        s.moved(6, true);
        s.movement_ended(false, false);
        s.turned();
        s.movement_ended(false, false);
        s.moved(2, false);
        s.movement_ended(true, false);
        assert_eq!(s.reply(Stat::TotalDistance), "8");
        assert_eq!(s.reply(Stat::TotalEffectiveDistance), "6");
        assert_eq!(s.reply(Stat::BestRunTurns), "1");
        assert_eq!(s.reply(Stat::BestRunEffectiveDistance), "6");
        // 6 + 1 + 0.1 × (6 + 1)
        assert_eq!(s.reply(Stat::Score), "7.7");
        assert_eq!(s.runs_finished, 1);
        // A reset penalises the next run's effective distance by 15.
        s.reset();
        s.moved(2, true);
        assert_eq!(s.reply(Stat::CurrentRunEffectiveDistance), "17");
        assert_eq!(s.reply(Stat::TotalEffectiveDistance), "23");
    }
}
