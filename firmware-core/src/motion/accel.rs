//! The stepper acceleration table of thesis §4.2.
//!
//! Step `n` of a constant-acceleration ramp lasts `T_n = C_n / f` where `C_n`
//! is a timer count at clock `f`. For an acceleration of β steps/s²,
//! `C_0 = f·√(2/β)` and `C_n = C_0(√(n+1) − √n)`; the firmware uses the
//! recurrence (4-11) `C_n = C_{n−1} − 2C_{n−1}/(4n+1)` with the special first
//! step (4-14) `C_1 = 0.4142·C_0`. A ramp that reaches table index `n` runs at
//! `f / C_n` steps/s, and it took `n` steps to get there (`n = s²/(2β)`), so
//! decelerating to index `m` takes `n − m` steps: the table read backwards is
//! the deceleration (4-13).
//!
//! The recurrence's ratio errors (table 4.3) from n = 2 on add up to 2.1 %:
//! the table's counts run that much longer than the exact ramp's, so index
//! `n` is `√(2βn)/1.021` steps/s. Speeds are looked up from the counts
//! themselves ([`AccelTable::index_for`]), so only the ramp is 4 % gentler
//! than β.

/// Entries in a table: index 511 is `√(2·β·511)` steps/s (1 011 steps/s at
/// the thesis' β = 1000), above the thesis' 500 entries.
pub const TABLE_LEN: usize = 512;

/// `C_0 = f·√(2/β)`, rounded to the nearest count.
pub const fn first_count(f_hz: u32, beta: u32) -> u32 {
    let beta = if beta == 0 { 1 } else { beta as u64 };
    let x = 2 * (f_hz as u64) * (f_hz as u64) / beta;
    let r = x.isqrt();
    // Round: r + ½ < √x  ⇔  r² + r < x (integers, so ≤ decides the tie).
    (if r * r + r < x { r + 1 } else { r }) as u32
}

/// One step of the acceleration recurrence (4-11): the count of step `n ≥ 2`
/// from that of step `n − 1`, rounded.
pub const fn accelerate(prev: u32, n: u32) -> u32 {
    let d = 4 * n as u64 + 1;
    let p = prev as u64;
    (p - (2 * p + d / 2) / d) as u32
}

/// One step of the deceleration recurrence (4-13): the count of step `i`
/// (1-based) of a ramp down over `m` steps, from that of step `i − 1`.
pub const fn decelerate(prev: u32, i: u32, m: u32) -> u32 {
    let d = (4 * m as i64 - 1) - 4 * i as i64;
    let d = if d < 1 { 1 } else { d as u64 };
    let p = prev as u64;
    (p + (2 * p + d / 2) / d) as u32
}

/// The timer counts of a constant-acceleration ramp, index 0 first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AccelTable {
    counts: [u32; TABLE_LEN],
}

impl AccelTable {
    /// The table for timer clock `f_hz` and acceleration `beta` steps/s².
    pub const fn new(f_hz: u32, beta: u32) -> AccelTable {
        let mut counts = [0u32; TABLE_LEN];
        counts[0] = first_count(f_hz, beta);
        // (4-14): 0.4142·C_0, rounded.
        counts[1] = ((counts[0] as u64 * 4142 + 5000) / 10000) as u32;
        let mut n = 2;
        while n < TABLE_LEN {
            counts[n] = accelerate(counts[n - 1], n as u32);
            n += 1;
        }
        AccelTable { counts }
    }

    /// The count of step `n` (clamped to the last entry).
    pub fn count(&self, n: u16) -> u32 {
        self.counts[(n as usize).min(TABLE_LEN - 1)]
    }

    /// The highest index whose speed does not exceed `steps_per_s` at clock
    /// `f_hz` (0 when even the first step is faster).
    pub fn index_for(&self, f_hz: u32, steps_per_s: u32) -> u16 {
        let mut n = 0;
        while n + 1 < TABLE_LEN && (self.counts[n + 1] as u64) * steps_per_s as u64 >= f_hz as u64 {
            n += 1;
        }
        n as u16
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;

    const F: u32 = 50_000_000;

    #[test]
    fn the_thesis_first_counts_at_50_mhz_and_1000_steps_per_s2() {
        let t = AccelTable::new(F, 1000);
        assert_eq!(t.count(0), 2_236_068);
        assert_eq!(t.count(1), 926_179);
    }

    fn exact(n: u32) -> f64 {
        let c0 = F as f64 * (2.0f64 / 1000.0).sqrt();
        c0 * (((n + 1) as f64).sqrt() - (n as f64).sqrt())
    }

    #[test]
    fn table_4_3_ratio_errors_of_the_recurrence() {
        // (n, exact C_n/C_{n−1}, relative error of (4-10)'s ratio) from table 4.3.
        let rows = [
            (1, 0.4142, 0.4485),
            (2, 0.7673, 0.0136),
            (3, 0.8430, 0.00370),
            (4, 0.8810, 0.00152),
            (5, 0.9041, 7.66e-4),
            (10, 0.9511, 9.42e-5),
            (100, 0.9950, 9.38e-8),
            (1000, 0.9995, 9.37e-11),
        ];
        for (n, ratio, err) in rows {
            let exact_ratio = exact(n) / exact(n - 1);
            let approx = 1.0 - 2.0 / (4.0 * n as f64 + 1.0);
            assert!((exact_ratio - ratio).abs() < 5e-5, "n={n}: {exact_ratio}");
            let e = (approx - exact_ratio).abs() / exact_ratio;
            assert!(
                (e - err).abs() / err < 0.02,
                "n={n}: error {e:e}, thesis {err:e}"
            );
        }
    }

    #[test]
    fn the_table_runs_a_steady_2_percent_behind_the_exact_ramp() {
        // The ratio errors of table 4.3 from n = 2 on sum to 2.1 %: after
        // the exact C_1 the recurrence's counts stay that much long, so the
        // table's speed at index n is √(2βn)/1.021 (β·0.96 in effect).
        let t = AccelTable::new(F, 1000);
        let err = |n: u16| t.count(n) as f64 / exact(n as u32) - 1.0;
        assert!(err(1).abs() < 1e-4);
        for n in 2..TABLE_LEN as u16 {
            assert!(t.count(n) < t.count(n - 1), "n={n}");
            assert!((0.013..0.0215).contains(&err(n)), "n={n}: {}", err(n));
        }
        assert!((err(500) - err(100)).abs() < 5e-4);
        let s500 = F as f64 / t.count(500) as f64;
        assert!((s500 - 1000.0 / 1.0212).abs() < 1.0, "{s500}");
        assert_eq!(t.index_for(F, 980), 500);
    }

    #[test]
    fn the_deceleration_recurrence_retraces_the_table() {
        let t = AccelTable::new(F, 1000);
        // A ramp of m steps ends on index m − 1; step i down is index m − 1 − i.
        let m = 400u32;
        let mut c = t.count((m - 1) as u16);
        for i in 1..m - 1 {
            c = decelerate(c, i, m);
            let back = t.count((m - 1 - i) as u16);
            let rel = (c as f64 / back as f64 - 1.0).abs();
            assert!(rel < 0.01, "i={i}: {c} vs {back}");
        }
    }
}
