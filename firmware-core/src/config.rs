//! The robot-specific constants the firmware is built with, the
//! acceleration tables made from them, and why a build cannot run.

use crate::brain::{ConfigError, MotionLimits};
use crate::motion::accel::AccelTable;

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
    /// Search speed on straights and (outer wheel) in turns, steps/s.
    pub search_speed: u32,
    /// Fast-run acceleration, steps/s².
    pub fast_accel: u32,
    /// Fast-run top speed, steps/s.
    pub fast_top_speed: u32,
    /// Fast-run speed of the outer wheel in turns, steps/s.
    pub fast_turn_speed: u32,
    /// Straight before and after a continuous turn's arc, µm: the arc's
    /// radius is half a cell less this.
    pub turn_straight_um: u32,
    /// Turn calibration: the arc's radius is made this much smaller, µm,
    /// so that it does not end outside its line (the tyres' lateral give
    /// and the yaw lag carry the mouse out; thesis §4.3: "the real K
    /// differs from R1/R2").
    pub turn_inset_um: i32,
    /// Turn calibration: how far the mouse ends behind the arc's end, µm;
    /// the straight after the arc is that much longer.
    pub turn_lag_um: u32,
    /// [`Config::turn_inset_um`] for fast-run turns (at the fast-run turn
    /// speed, from the fast-run table), µm.
    pub fast_turn_inset_um: i32,
    /// [`Config::turn_lag_um`] for fast-run turns, µm.
    pub fast_turn_lag_um: u32,
    /// Continuous 90° turns in the search (else stop and pivot, §4.3).
    pub search_continuous_turns: bool,
    /// Continuous 90° turns in fast runs.
    pub fast_continuous_turns: bool,
    /// Peak wheel speed of a pivot, steps/s (search table).
    pub pivot_speed: u32,
    /// Travel left to the stop point when the front sensor first reports
    /// [`FRONT_NEAR`], µm.
    pub align_um: u32,
    /// Axle to the next cell edge when the front sensor first reports
    /// [`FRONT_EDGE`], µm.
    pub edge_at_front_um: u32,
    /// Axle to the next cell edge when a side sensor (U1, U5) stops seeing
    /// a wall (the far face of a post), µm.
    pub edge_at_wall_end_um: u32,
    /// Axle to the next cell edge when a side sensor starts seeing a wall
    /// (the near face of a post), µm.
    pub edge_at_wall_start_um: u32,
    /// Fewest left-motor steps between two posture corrections.
    pub posture_gap: u16,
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
    /// Steps in half the body's yaw period ([`Config::yaw_half_period_us`])
    /// at `counts` timer counts a step; 0 if that is 0.
    pub fn yaw_half_period_steps(&self, counts: u32) -> u16 {
        let half = self
            .yaw_half_period_us
            .saturating_mul(self.timer_hz / 1_000_000);
        (half / counts.max(1)).min(u16::MAX as u32) as u16
    }

    /// Inner and outer wheel radii of a continuous 90° turn, µm.
    pub(crate) fn turn_radii(&self) -> (u64, u64) {
        let radius = (self.cell_mm as u64 * 500).saturating_sub(self.turn_straight_um as u64);
        let half_track = self.track_um as u64 / 2;
        (radius.saturating_sub(half_track), radius + half_track)
    }

    /// The motion limits the fast-run plan assumes: the fast-run
    /// acceleration and top speed, and a turn's centre speed, (1 + K)/2 of
    /// the outer wheel's.
    pub fn fast_limits(&self) -> MotionLimits {
        let mm_s = |steps: u32| (steps as u64 * self.step_nm as u64 / 1_000_000) as u32;
        let (r1, r2) = self.turn_radii();
        let turn_centre = (self.fast_turn_speed as u64 * (r1 + r2) / (2 * r2)) as u32;
        MotionLimits {
            cell_mm: self.cell_mm,
            accel_mm_s2: mm_s(self.fast_accel).max(1),
            top_speed_mm_s: mm_s(self.fast_top_speed).max(1),
            turn_speed_mm_s: mm_s(turn_centre).max(1),
        }
    }
}

/// The two acceleration tables; constant data (flash on the board).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tables {
    /// Search table (search acceleration).
    pub search: AccelTable,
    /// Fast-run table (fast-run acceleration).
    pub fast: AccelTable,
}

impl Tables {
    /// The tables a configuration uses.
    pub const fn new(cfg: &Config) -> Tables {
        Tables {
            search: AccelTable::new(cfg.timer_hz, cfg.search_accel),
            fast: AccelTable::new(cfg.timer_hz, cfg.fast_accel),
        }
    }
}

/// Why the firmware cannot run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FirmwareError {
    /// The maze brain refused the configuration.
    Search(ConfigError),
    /// A step length, track or speed of zero, or a track wider than a cell.
    Geometry,
}
