//! The robot-specific constants the firmware is built with, the
//! acceleration tables made from them, and why a build cannot run.

use crate::brain::{ConfigError, MotionLimits};
use crate::motion::accel::AccelTable;
use crate::motion::arc::Geometry;

/// The robot-specific constants the firmware is built with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Config {
    /// Timer clock, Hz (50 MHz on the LM3S615).
    pub timer_hz: u32,
    /// Wheel travel per step, nm.
    pub step_nm: u32,
    /// Track: distance between the wheels' contact lines, µm.
    pub track_um: u32,
    /// Cell pitch, mm.
    pub cell_mm: u32,
    /// Search-run acceleration, steps/s² (the thesis' β = 1000).
    pub search_accel: u32,
    /// Search speed on straights, steps/s.
    pub search_speed: u32,
    /// Search speed into and in continuous turns (the outer wheel's in
    /// the thesis' turns, the centre's in clothoids), steps/s: the lead-in
    /// straight slows to it from [`Config::search_speed`].
    pub search_turn_speed: u32,
    /// The search's straights sprint (0: they cruise at
    /// [`Config::search_speed`]): a cell's straight from edge to edge
    /// (on the way home, a move's straight) ramps up toward this speed,
    /// steps/s, and back down to [`Config::search_turn_speed`] at the next
    /// edge, where the next cell may turn; the posture corrects on the
    /// ramp.
    pub search_sprint_speed: u16,
    /// Search speed into and in a continuous turn right after another (a
    /// staircase's), steps/s (0: [`Config::search_turn_speed`]; at most
    /// that). Once the search's dropout guard trips
    /// ([`Config::SEARCH_GUARD_READS`]) every search turn is a staircase's.
    pub search_stair_turn_speed: u16,
    /// The straight before and after a staircase turn's arc in the search,
    /// µm (0: [`Config::turn_straight_um`]): between two arcs the walls
    /// need room to correct the heading.
    pub search_stair_turn_straight_um: u16,
    /// Fast-run acceleration, steps/s².
    pub fast_accel: u32,
    /// Fast-run top speed, steps/s.
    pub fast_top_speed: u32,
    /// Fast-run speed of a straight long enough to cruise a cell at it,
    /// steps/s (at least [`Config::fast_top_speed`]): the posture corrects
    /// only while cruising, so a straight goes faster than the top speed
    /// only as far as a cell of cruise is still left at the speed it
    /// reaches.
    pub fast_sprint_speed: u32,
    /// Fast-run speed into and in turns (the outer wheel's in the thesis'
    /// turns, the centre's in clothoids), steps/s.
    pub fast_turn_speed: u32,
    /// Fast-run speed into and in a turn of a staircase, steps/s: a turn
    /// with less than a cell of straight before or after it, where the
    /// straights beside the arcs are too short for the walls to fix the
    /// mouse between them (at most [`Config::fast_turn_speed`]).
    pub fast_stair_turn_speed: u32,
    /// Straight before and after a search turn's arc, µm: the arc's
    /// radius is half a cell less this (a u16: at most 65 mm, and the
    /// firmware's RAM is full).
    pub turn_straight_um: u16,
    /// [`Config::turn_straight_um`] for fast-run turns, µm.
    pub fast_turn_straight_um: u16,
    /// Turn calibration: the arc's radius is made this much smaller, µm,
    /// so that it does not end outside its line (the tyres' lateral give
    /// and the yaw lag carry the mouse out; thesis §4.3: "the real K
    /// differs from R1/R2").
    pub turn_inset_um: i16,
    /// Turn calibration: how far the mouse ends behind the arc's end, µm;
    /// the straight after the arc is that much longer.
    pub turn_lag_um: u16,
    /// [`Config::turn_inset_um`] for fast-run turns (at the fast-run turn
    /// speed, from the fast-run table), µm.
    pub fast_turn_inset_um: i16,
    /// [`Config::turn_lag_um`] for fast-run turns, µm.
    pub fast_turn_lag_um: u16,
    /// The search's continuous turns are clothoids at the straight's speed
    /// (else the thesis': the outer wheel at that speed, the inner one
    /// slowed; [`crate::motion::arc`]).
    pub search_clothoid_turns: bool,
    /// The fast runs' continuous turns are clothoids.
    pub fast_clothoid_turns: bool,
    /// Continuous 90° turns in the search (else stop and pivot, §4.3).
    pub search_continuous_turns: bool,
    /// Continuous 90° turns in fast runs.
    pub fast_continuous_turns: bool,
    /// Fast runs correct their posture while a straight accelerates as
    /// well as while it cruises, and a straight faster than
    /// `fast_top_speed` sprints as far as it can ramp up and down again
    /// (else only as far as a cell of cruise is left at the speed it
    /// reaches, the posture correcting only while cruising).
    pub fast_ramp_corrections: bool,
    /// The share of the side receivers' readings of the walls the search
    /// found, ‰, that may miss them before the fast runs are guarded (0:
    /// never): they then correct only while cruising, with the step gap
    /// alone, and sprint to [`Config::guarded_sprint_speed`] only as far
    /// as a cell of cruise is left. Judged once [`Config::GUARD_READS`]
    /// readings are in.
    pub dropout_guard_permille: u16,
    /// A guarded fast run's sprint speed, steps/s (at least
    /// [`Config::fast_top_speed`] when the guard is on).
    pub guarded_sprint_speed: u16,
    /// Peak wheel speed of a pivot, steps/s (search table).
    pub pivot_speed: u32,
    /// Travel left to the stop point when the front sensor first reports
    /// [`FRONT_NEAR`], µm.
    pub align_um: u32,
    /// Axle to the next cell edge when the front sensor first reports
    /// [`FRONT_EDGE`], µm.
    pub edge_at_front_um: u32,
    /// The same for [`FRONT_EDGE_FAST`], the edge level fast runs read.
    pub fast_edge_at_front_um: u32,
    /// Axle to the next cell edge when a side sensor (U1, U5) stops seeing
    /// a wall (the far face of a post), µm.
    pub edge_at_wall_end_um: u32,
    /// Axle to the next cell edge when a side sensor starts seeing a wall
    /// (the near face of a post), µm.
    pub edge_at_wall_start_um: u32,
    /// Fewest left-motor steps between two posture corrections.
    pub posture_gap: u16,
    /// Shortest time between two posture corrections, µs (0: the steps
    /// alone): at speed `posture_gap`'s steps come close together (6 ms
    /// at 1950 steps/s).
    pub posture_gap_us: u32,
    /// Half the period at which the body rings in yaw on its tyres and
    /// motors, µs: faster than the search speed a posture correction is
    /// made in two halves this far apart, so that the ringing the first
    /// starts the second cancels (0: in one piece).
    pub yaw_half_period_us: u32,
    /// Time kept in hand to start a fast run (the run, the way home and a
    /// margin), ms: no fast run starts later than `time_limit_ms` less it.
    pub reserve_ms: u32,
    /// Fast runs after the search run.
    pub fast_runs: u8,
    /// Competition time limit, ms.
    pub time_limit_ms: u32,
}

impl Config {
    /// Side-wall readings the search must have made before the dropout
    /// guard judges them (a search of a few cells reads a few hundred).
    pub const GUARD_READS: u16 = 1000;

    /// Side-wall readings before the search's sprints are judged
    /// ([`Config::search_sprint_speed`]): healthy receivers miss none of
    /// the walls, and at 20 % dropouts about 13 of 64 are missed, where
    /// a 5 % guard stops the sprints from 4.
    pub const SEARCH_GUARD_READS: u16 = 64;

    /// Steps in half the body's yaw period ([`Config::yaw_half_period_us`])
    /// at `counts` timer counts a step; 0 if that is 0.
    pub fn yaw_half_period_steps(&self, counts: u32) -> u16 {
        let half = self
            .yaw_half_period_us
            .saturating_mul(self.timer_hz / 1_000_000);
        (half / counts.max(1)).min(u16::MAX as u32) as u16
    }

    /// The search's speed in a staircase's turns, steps/s
    /// ([`Config::search_stair_turn_speed`]).
    pub fn stair_turn_speed(&self) -> u32 {
        match self.search_stair_turn_speed as u32 {
            0 => self.search_turn_speed,
            v => v.min(self.search_turn_speed),
        }
    }

    /// This configuration with the search's turns its staircase turns'
    /// ([`Config::search_stair_turn_straight_um`]).
    pub const fn stair_turns(&self) -> Config {
        let mut cfg = *self;
        if self.search_stair_turn_straight_um > 0 {
            cfg.turn_straight_um = self.search_stair_turn_straight_um;
        }
        cfg
    }

    /// The straight before and after a continuous 90° turn's arc (a fast
    /// run's if `fast`, else the search's), µm.
    pub const fn turn_straight(&self, fast: bool) -> u64 {
        if fast {
            self.fast_turn_straight_um as u64
        } else {
            self.turn_straight_um as u64
        }
    }

    /// The radius of a continuous 90° turn's arc (a fast run's if `fast`,
    /// else the search's), µm: half a cell less its straights.
    const fn turn_radius(&self, fast: bool) -> u64 {
        (self.cell_mm as u64 * 500).saturating_sub(self.turn_straight(fast))
    }

    /// Inner and outer wheel radii of a continuous 90° turn (a fast
    /// run's if `fast`, else the search's), µm.
    pub(crate) fn turn_radii(&self, fast: bool) -> (u64, u64) {
        let radius = self.turn_radius(fast);
        let half_track = self.track_um as u64 / 2;
        (radius.saturating_sub(half_track), radius + half_track)
    }

    /// How far a clothoid turn's wheels part at its arc, steps/s, for a
    /// turn at `speed` steps/s: each wheel's speed changes by Δ = v·b/R
    /// (b half the track, R the turn's radius; a fast run's turn if
    /// `fast`, else the search's).
    pub const fn turn_parting(&self, speed: u32, fast: bool) -> u64 {
        let radius = self.turn_radius(fast);
        speed as u64 * (self.track_um as u64 / 2) / if radius == 0 { 1 } else { radius }
    }

    /// The acceleration at which a clothoid turn's wheels part, steps/s²,
    /// for a turn at `speed` steps/s: each wheel changes speed by
    /// [`Config::turn_parting`] over the body's whole yaw period (twice [`Config::yaw_half_period_us`]), so that the
    /// yaw rate's ramp leaves little ringing behind it: none on an undamped
    /// mode, and on the twin's (damping ratio 0.16) an overshoot of 8 %
    /// (`mousetwin validate`'s turn check). Without a yaw period, over
    /// 0.1 s. A
    /// fast run's turn if `fast`, else the search's.
    pub const fn turn_accel(&self, speed: u32, fast: bool) -> u32 {
        let delta = self.turn_parting(speed, fast);
        let period_us = if self.yaw_half_period_us == 0 {
            100_000
        } else {
            2 * self.yaw_half_period_us as u64
        };
        let beta = delta * 1_000_000 / period_us;
        if beta == 0 { 1 } else { beta as u32 }
    }

    /// A continuous turn's geometry (a fast run's if `fast`, else the
    /// search's), its radius drawn in by `inset_um`, a clothoid or the
    /// thesis' turn.
    pub fn turn_geometry(&self, inset_um: i64, clothoid: bool, fast: bool) -> Geometry {
        let (r1, r2) = self.turn_radii(fast);
        Geometry {
            radius_um: ((r1 + r2) / 2).saturating_add_signed(-inset_um),
            half_track_um: self.track_um as u64 / 2,
            step_nm: self.step_nm as u64,
            timer_hz: self.timer_hz,
            clothoid,
        }
    }

    /// The motion limits the fast-run plan assumes: the fast-run
    /// acceleration and top speed, and a turn's centre speed ((1 + K)/2 of
    /// the outer wheel's in the thesis' turns).
    pub fn fast_limits(&self) -> MotionLimits {
        let mm_s = |steps: u32| (steps as u64 * self.step_nm as u64 / 1_000_000) as u32;
        let (r1, r2) = self.turn_radii(true);
        let turn_centre = if self.fast_clothoid_turns {
            self.fast_turn_speed
        } else {
            (self.fast_turn_speed as u64 * (r1 + r2) / (2 * r2)) as u32
        };
        MotionLimits {
            cell_mm: self.cell_mm,
            accel_mm_s2: mm_s(self.fast_accel).max(1),
            top_speed_mm_s: mm_s(self.fast_top_speed).max(1),
            turn_speed_mm_s: mm_s(turn_centre).max(1),
        }
    }
}

/// The acceleration tables; constant data (flash on the board: 2 KiB
/// each, 8 KiB of the LM3S615's 32 KiB).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tables {
    /// Search table (search acceleration).
    pub search: AccelTable,
    /// Fast-run table (fast-run acceleration).
    pub fast: AccelTable,
    /// The search's clothoid turns: their wheels part along it
    /// ([`Config::turn_accel`] at the search's turn speed).
    pub search_turn: AccelTable,
    /// The fast runs' clothoid turns ([`Config::turn_accel`] at the
    /// fast-run turn speed).
    pub fast_turn: AccelTable,
}

impl Tables {
    /// The tables a configuration uses.
    pub const fn new(cfg: &Config) -> Tables {
        Tables {
            search: AccelTable::new(cfg.timer_hz, cfg.search_accel),
            fast: AccelTable::new(cfg.timer_hz, cfg.fast_accel),
            search_turn: AccelTable::new(
                cfg.timer_hz,
                cfg.turn_accel(cfg.search_turn_speed, false),
            ),
            fast_turn: AccelTable::new(cfg.timer_hz, cfg.turn_accel(cfg.fast_turn_speed, true)),
        }
    }
}

/// Why the firmware cannot run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FirmwareError {
    /// The maze brain refused the configuration.
    Search(ConfigError),
    /// A step length, track or speed of zero, a track wider than a cell, a
    /// staircase turn speed above the fast-run turn speed, or a sprint
    /// speed below the fast-run top speed.
    Geometry,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mock::THESIS;

    #[test]
    fn the_search_and_the_fast_runs_turn_on_arcs_of_their_own_straights() {
        // The `sprint-search` profile: the search's arcs with 40 mm
        // straights (50 mm radius), the fast runs' with 25 mm (65 mm).
        let cfg = Config {
            turn_straight_um: 40_000,
            fast_turn_straight_um: 25_000,
            ..THESIS
        };
        assert_eq!(cfg.turn_geometry(0, true, false).radius_um, 50_000);
        assert_eq!(cfg.turn_geometry(0, true, true).radius_um, 65_000);
        assert_eq!(cfg.turn_radii(false), (14_000, 86_000));
        // The wheels part over the same yaw period: faster on the tighter
        // arc.
        assert!(cfg.turn_accel(450, false) > cfg.turn_accel(450, true));
    }
}
