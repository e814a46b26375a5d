//! The bound: the least time physics allows along the path a fast run
//! drove, for the robot file's body, tyres and motors.
//!
//! The path is the cells the run entered, driven as the firmware drives
//! them: from rest at the start cell's centre, whole cells straight, each
//! 90° turn a lead-in straight, a quarter circle and a lead-out straight
//! inside its cell (`turn_straight_mm`, the arc's radius half a cell less
//! it), to rest at the centre of the goal cell it enters. Along it, a
//! forward pass accelerates and a backward pass brakes as hard as both
//! wheels allow at each point: each wheel pushes half of `m·a_x` plus the
//! loaded skid's drag along, and half of `m·v²·κ` across, inside the
//! friction circle `μ·N` of its own load (weight transfer,
//! [`crate::physics::load`]), and its motor gives the torque for that and
//! for the rotor's own acceleration within the pull-out torque at the
//! wheel's step rate. The full μ counts, not the firmware's grip margin.
//! Given a share of the grip and of the pull-out torque (the robot's
//! `grip_margin`), the same profile is the firmware's own envelope: the
//! least time within the limits its motion is held to.
//! The bound is the time from the start cell's edge to the goal cell's,
//! as the judge times a run. `docs/physics.md` derives it and checks it on
//! a hand-computed case.

use firmware_core::{Cell, Dir, Rel};

use crate::physics::load::Support;
use crate::physics::stepper::MotorModel;
use crate::robot::{FirmwareParams, Robot};

/// Path resolution, m.
const DS: f64 = 0.001;

/// The accelerations searched lie below this, m/s².
const A_MAX: f64 = 60.0;

/// The acceleration limit's resolution, m/s²: 60 m/s² / 2²⁴, far finer
/// than any figure printed.
const A_TOL: f64 = A_MAX / 16_777_216.0;

/// The first step of the search from the last sample's limit, m/s².
const A_NEAR: f64 = 1e-3;

/// The least-time profile's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct Bound {
    /// From the start cell's edge to the goal cell's, s.
    pub time_s: f64,
    /// The highest speed on the way, m/s.
    pub top_m_s: f64,
    /// The time in each cell between the start and the goal (the path's
    /// second cell first), edge to edge, s: they add up to `time_s`.
    pub cell_s: Vec<f64>,
}

/// One wheel's share of the body, and the limits it works within.
struct Body {
    mass: f64,
    /// The share of the pull-out torque the motors may use.
    share: f64,
    mu: f64,
    skid_mu: f64,
    half_track: f64,
    wheel_r: f64,
    step_m: f64,
    rotor: f64,
    support: Support,
    motor: MotorModel,
}

impl Body {
    /// The body of `robot` allowed `share` of its tyres' grip and of its
    /// motors' pull-out torque.
    fn of(robot: &Robot, share: f64) -> Body {
        Body {
            mass: robot.mass_kg,
            share,
            mu: robot.tyre_mu * share,
            skid_mu: robot.skid_mu,
            half_track: robot.track_mm / 2000.0,
            wheel_r: robot.wheel_radius_mm / 1000.0,
            step_m: robot.step_m(),
            rotor: robot.motor.rotor_inertia_kg_m2,
            support: Support::new(robot),
            motor: MotorModel::new(&robot.motor),
        }
    }

    /// Whether the body can move at `v` on curvature `kappa` (1/m, left
    /// positive) with forward acceleration `a`.
    fn holds(&self, v: f64, kappa: f64, a: f64) -> bool {
        let lateral = v * v * kappa;
        let loads = self.support.loads(a, lateral);
        let drag = self.skid_mu * (loads.skids[0] + loads.skids[1]);
        let along = (self.mass * a + drag) / 2.0;
        let across = self.mass * lateral / 2.0;
        [-1.0, 1.0]
            .into_iter()
            .zip(loads.wheels)
            .all(|(side, load)| {
                let k = 1.0 + side * kappa * self.half_track;
                let torque = along * self.wheel_r + self.rotor * a * k / self.wheel_r;
                let steps_s = v * k / self.step_m;
                along.hypot(across) <= self.mu * load
                    && torque.abs() <= self.motor.pull_out(steps_s) * self.share
            })
    }

    /// The largest `a` in `[0, A_MAX)` (signed by `sign`) the body holds,
    /// to [`A_TOL`], searched from `near` (the last sample's: the limit
    /// moves little from one millimetre to the next, so a bracket found by
    /// steps from it is narrower than `[0, A_MAX)`).
    fn most(&self, v: f64, kappa: f64, sign: f64, near: f64) -> f64 {
        let holds = |a: f64| self.holds(v, kappa, sign * a);
        if !holds(0.0) {
            return 0.0;
        }
        // lo is held, hi is not (A_MAX taken as not held).
        let (mut lo, mut hi) = (0.0, A_MAX);
        if near > 0.0 && near < A_MAX {
            let mut step = A_NEAR;
            if holds(near) {
                lo = near;
                while lo + step < hi {
                    if holds(lo + step) {
                        lo += step;
                        step *= 2.0;
                    } else {
                        hi = lo + step;
                    }
                }
            } else {
                hi = near;
                while hi - step > lo {
                    if holds(hi - step) {
                        lo = hi - step;
                    } else {
                        hi -= step;
                        step *= 2.0;
                    }
                }
            }
        }
        while hi - lo > A_TOL {
            let mid = (lo + hi) / 2.0;
            if holds(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// The highest speed the body holds on curvature `kappa`.
    fn top(&self, kappa: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, 20.0);
        for _ in 0..50 {
            let mid = (lo + hi) / 2.0;
            if self.holds(mid, kappa, 0.0) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }
}

/// What a cell between the start and the goal is on a path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Piece {
    /// Driven straight through.
    Straight,
    /// A 90° turn whose neighbours on the path are straight (or the start
    /// or the goal).
    Turn,
    /// A 90° turn next to another: a staircase, with no cell of straight
    /// between the two.
    Staircase,
}

/// The piece each cell between the start and the goal of `cells` (start
/// first, each next to the one before) is, in order; None when the cells
/// do not make a path.
pub fn pieces(cells: &[Cell]) -> Option<Vec<Piece>> {
    let headings = headings(cells)?;
    // Cell k + 1 turns when the steps into it and out of it differ.
    let turns: Vec<bool> = headings.windows(2).map(|w| w[0] != w[1]).collect();
    let piece = |i: usize| {
        let next_to_turn = (i > 0 && turns[i - 1]) || turns.get(i + 1) == Some(&true);
        match (turns[i], next_to_turn) {
            (false, _) => Piece::Straight,
            (true, false) => Piece::Turn,
            (true, true) => Piece::Staircase,
        }
    };
    Some((0..turns.len()).map(piece).collect())
}

/// The direction of each step of the path of `cells`, None where two
/// cells in a row are not neighbours.
fn headings(cells: &[Cell]) -> Option<Vec<Dir>> {
    let heading = |a: Cell, b: Cell| match (b.x as i16 - a.x as i16, b.y as i16 - a.y as i16) {
        (0, 1) => Some(Dir::North),
        (1, 0) => Some(Dir::East),
        (0, -1) => Some(Dir::South),
        (-1, 0) => Some(Dir::West),
        _ => None,
    };
    cells.windows(2).map(|w| heading(w[0], w[1])).collect()
}

/// The curvature along the path of `cells` (start first, each next to the
/// one before), sampled every [`DS`]: half a cell out of the start, a
/// cell or a turn per cell, half a cell into the last; with each sample,
/// the index in `cells` of the cell it lies in. None when the cells do not
/// make such a path (a gap, a 180° turn).
fn curvature(cells: &[Cell], cell_m: f64, turn_straight_m: f64) -> Option<Vec<(f64, usize)>> {
    let headings = headings(cells)?;
    if headings.is_empty() {
        return None;
    }
    // (length, curvature, cell) of each piece; heading i leads into
    // cell i + 1.
    let mut pieces = vec![(cell_m / 2.0, 0.0, 0)];
    for (i, &h) in headings.iter().enumerate() {
        let next = headings.get(i + 1).copied();
        match next.map(|n| h.rel_to(n)) {
            None => pieces.push((cell_m / 2.0, 0.0, i + 1)),
            Some(Rel::Front) => pieces.push((cell_m, 0.0, i + 1)),
            Some(turn @ (Rel::Left | Rel::Right)) => {
                let r = cell_m / 2.0 - turn_straight_m;
                let k = if turn == Rel::Left { 1.0 / r } else { -1.0 / r };
                pieces.push((turn_straight_m, 0.0, i + 1));
                pieces.push((std::f64::consts::FRAC_PI_2 * r, k, i + 1));
                pieces.push((turn_straight_m, 0.0, i + 1));
            }
            Some(Rel::Back) => return None,
        }
    }
    let mut out = Vec::new();
    for (length, kappa, cell) in pieces {
        let n = (length / DS).round() as usize;
        out.extend(std::iter::repeat_n((kappa, cell), n));
    }
    Some(out)
}

/// The bound along `cells` for `robot` in a maze of `cell_m` pitch, with
/// the turn geometry of `profile`, the tyres' grip and the motors'
/// pull-out torque used up to `share` of them (1 for the bound physics
/// allows, the robot's grip margin for the firmware's own envelope).
pub fn bound(
    robot: &Robot,
    profile: &FirmwareParams,
    cells: &[Cell],
    cell_m: f64,
    share: f64,
) -> Option<Bound> {
    let samples = curvature(cells, cell_m, profile.turn_straight(true) / 1000.0)?;
    let kappa: Vec<f64> = samples.iter().map(|s| s.0).collect();
    let body = Body::of(robot, share);
    let n = kappa.len();
    // The speed cap of each distinct curvature (straights and arcs).
    let mut caps: Vec<(f64, f64)> = Vec::new();
    let mut cap = |k: f64| {
        if let Some(&(_, v)) = caps.iter().find(|c| c.0 == k) {
            return v;
        }
        let v = body.top(k);
        caps.push((k, v));
        v
    };
    // v[i] is the speed at distance i·DS; 0 at both ends.
    let mut v: Vec<f64> = (0..=n).map(|i| cap(kappa[i.min(n - 1)])).collect();
    v[0] = 0.0;
    v[n] = 0.0;
    // (Where the cap already holds the speed down, the limit need not be
    // searched: v_next ≤ v ≤ √(v² + 2a·ds) for any a ≥ 0.)
    let mut a = 0.0;
    for i in 0..n {
        if v[i + 1] > v[i] {
            a = body.most(v[i], kappa[i], 1.0, a);
            v[i + 1] = v[i + 1].min((v[i] * v[i] + 2.0 * a * DS).sqrt());
        }
    }
    let mut b = 0.0;
    for i in (0..n).rev() {
        if v[i] > v[i + 1] {
            b = body.most(v[i + 1], kappa[i], -1.0, b);
            v[i] = v[i].min((v[i + 1] * v[i + 1] + 2.0 * b * DS).sqrt());
        }
    }
    let (from, to) = (
        (cell_m / 2.0 / DS).round() as usize,
        n - (cell_m / 2.0 / DS).round() as usize,
    );
    // The timed samples lie in the cells between the start and the goal.
    let mut cell_s = vec![0.0; cells.len().saturating_sub(2)];
    let mut time_s = 0.0;
    for i in from..to {
        let dt = 2.0 * DS / (v[i] + v[i + 1]).max(1e-9);
        time_s += dt;
        if let Some(t) = cell_s.get_mut(samples[i].1.wrapping_sub(1)) {
            *t += dt;
        }
    }
    let top_m_s = v.iter().copied().fold(0.0, f64::max);
    Some(Bound {
        time_s,
        top_m_s,
        cell_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The thesis robot with the simplest body: no weight transfer, no
    /// skid drag, no rotor, a motor that never limits.
    fn point_mass() -> Robot {
        let mut r = crate::scene::builtin().robot;
        r.com_height_mm = 0.0;
        r.com_ahead_mm = 0.0;
        r.skid_mu = 0.0;
        r.motor.rotor_inertia_kg_m2 = 1e-12;
        r.motor.pull_out = vec![(0.0, 1e6)];
        r
    }

    fn column(n: u8) -> Vec<Cell> {
        (0..n).map(|y| Cell::new(0, y)).collect()
    }

    #[test]
    fn a_straight_is_a_triangle_at_mu_g() {
        // Five cells from centre to centre, 0.72 m at a = μ·g each way:
        // v = √(2as) to the middle and back; timed from 90 mm to 90 mm
        // before the end: t = 2(√(2·0.36/a) − √(2·0.09/a)).
        let r = point_mass();
        let a = r.tyre_mu * crate::robot::G;
        let want = 2.0 * ((2.0 * 0.36 / a).sqrt() - (2.0 * 0.09 / a).sqrt());
        let b = bound(&r, &r.profiles["thesis"], &column(5), 0.18, 1.0).unwrap();
        assert!(
            (b.time_s / want - 1.0).abs() < 2e-3,
            "{} s, want {want} s",
            b.time_s
        );
        assert!((b.top_m_s - (2.0 * a * 0.36).sqrt()).abs() < 0.01);
        // At half the grip, a = μ·g/2: t ∝ 1/√a, √2 times as long.
        let half = bound(&r, &r.profiles["thesis"], &column(5), 0.18, 0.5).unwrap();
        let want = want * 2f64.sqrt();
        assert!(
            (half.time_s / want - 1.0).abs() < 2e-3,
            "{} s, want {want} s",
            half.time_s
        );
    }

    #[test]
    fn at_a_share_of_the_pull_out_torque_a_motor_bound_straight_is_slower() {
        // The thesis robot's own motors on a long straight: above some
        // step rate the pull-out torque, not the grip, caps the speed; a
        // share of the torque (and of the grip) caps it lower.
        let r = crate::scene::builtin().robot;
        let full = bound(&r, &r.profiles["thesis"], &column(16), 0.18, 1.0).unwrap();
        let margin = bound(&r, &r.profiles["thesis"], &column(16), 0.18, r.grip_margin).unwrap();
        assert!(margin.top_m_s < full.top_m_s);
        assert!(margin.time_s > full.time_s);
        // With tyres that never slide, only the torque's share is left: a
        // half share is the motor with half its pull-out torque.
        let mut grippy = r.clone();
        grippy.tyre_mu = 100.0;
        let half_share = bound(&grippy, &r.profiles["thesis"], &column(16), 0.18, 0.5).unwrap();
        let mut weak = grippy.clone();
        for p in &mut weak.motor.pull_out {
            p.1 *= 0.5;
        }
        let half_motor = bound(&weak, &r.profiles["thesis"], &column(16), 0.18, 1.0).unwrap();
        let whole = bound(&grippy, &r.profiles["thesis"], &column(16), 0.18, 1.0).unwrap();
        assert!(half_share.time_s > whole.time_s);
        assert!(
            (half_share.time_s / half_motor.time_s - 1.0).abs() < 1e-9,
            "{} s against {} s",
            half_share.time_s,
            half_motor.time_s
        );
    }

    #[test]
    fn the_cells_times_add_up_to_the_bound_and_a_staircase_is_told_from_a_turn() {
        // Up two, right (a turn), right, up (a turn), right (a turn: the
        // two make a staircase), right into the goal.
        let r = crate::scene::builtin().robot;
        let cells = [
            (0, 0),
            (0, 1),
            (0, 2),
            (1, 2),
            (2, 2),
            (2, 3),
            (3, 3),
            (4, 3),
        ]
        .map(|(x, y)| Cell::new(x, y));
        let b = bound(&r, &r.profiles["fast"], &cells, 0.18, 1.0).unwrap();
        assert_eq!(b.cell_s.len(), cells.len() - 2);
        let sum: f64 = b.cell_s.iter().sum();
        assert!((sum - b.time_s).abs() < 1e-9, "{sum} against {}", b.time_s);
        assert!(b.cell_s.iter().all(|&t| t > 0.0));
        use Piece::*;
        assert_eq!(
            pieces(&cells).unwrap(),
            [Straight, Turn, Straight, Staircase, Staircase, Straight]
        );
        // A turn's cell is driven slower than a straight's, though its
        // path is shorter (152 mm against 180).
        assert!(b.cell_s[1] > b.cell_s[0]);
    }

    #[test]
    fn a_turn_is_driven_at_the_speed_whose_v2_over_r_is_mu_g() {
        // Three cells up, a right turn in the third, two cells east: the
        // arc (R = 65 mm) at v = √(μ·g·R), the straights at μ·g to and
        // from it.
        let r = point_mass();
        let mu_g = r.tyre_mu * crate::robot::G;
        let cells = [(0, 0), (0, 1), (0, 2), (1, 2), (2, 2)].map(|(x, y)| Cell::new(x, y));
        let b = bound(&r, &r.profiles["thesis"], &cells, 0.18, 1.0).unwrap();
        let radius = 0.065;
        let vc = (mu_g * radius).sqrt();
        // Start centre to the arc: 90 + 180 + 25 mm; the arc; arc to the
        // goal centre: 25 + 180 + 90 mm (accelerate then brake to rest).
        let (s1, arc, s2) = (0.295, std::f64::consts::FRAC_PI_2 * radius, 0.295);
        // t over [x0, x1] from rest at x = 0 at constant a: √(2x1/a) − √(2x0/a).
        let from_rest = |x0: f64, x1: f64| (2.0 * x1 / mu_g).sqrt() - (2.0 * x0 / mu_g).sqrt();
        // Leg 1: accelerate from rest, brake to vc at its end: the peak
        // where v² = 2a·x = vc² + 2a·(s1 − x).
        let peak = |s: f64| (s + vc * vc / (2.0 * mu_g)) / 2.0;
        let leg = |s: f64, x0: f64| {
            let xp = peak(s);
            let vp = (2.0 * mu_g * xp).sqrt();
            from_rest(x0, xp) + (vp - vc) / mu_g
        };
        let want = leg(s1, 0.09) + arc / vc + leg(s2, 0.09);
        assert!(
            (b.time_s / want - 1.0).abs() < 3e-3,
            "{} s, want {want} s",
            b.time_s
        );
    }
}
