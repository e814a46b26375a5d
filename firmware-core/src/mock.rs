//! A mock board for the firmware's tests and examples: step pulses are
//! counted, the motor timers fire on a tick clock that the caller advances
//! ([`MockBoard::fire_next`]), and the receivers report what the caller
//! says ([`codes`]). No physics: a step is a step.
//!
//! The physics twin's board (in `mousetwin`) implements the same
//! [`Board`] against a rapier world.

use crate::board::{Board, FRONT_WALL, SENSORS, SIDE_NEAR, SIDE_NONE};
use crate::brain::Walls;
use crate::config::Config;
use crate::motion::motor::Motor;
use crate::run::Firmware;

/// The firmware constants the shipped robot file's `thesis` profile
/// (`scenes/robots/thesis-stepper.ron`) gives on a 180 mm maze with one
/// fast run and a 900 s limit (a test in `tests/`
/// checks that the two agree).
pub const THESIS: Config = Config {
    timer_hz: 50_000_000,
    step_nm: 785_398,
    track_um: 72_000,
    cell_mm: 180,
    search_accel: 1000,
    search_speed: 200,
    search_turn_speed: 200,
    fast_accel: 4000,
    fast_top_speed: 1000,
    search_sprint_speed: 0,
    search_stair_turn_speed: 0,
    search_stair_turn_straight_um: 0,
    fast_sprint_speed: 1000,
    fast_turn_speed: 200,
    fast_stair_turn_speed: 200,
    pivot_speed: 300,
    turn_straight_um: 25_000,
    fast_turn_straight_um: 25_000,
    turn_inset_um: 300,
    turn_lag_um: 1_600,
    fast_turn_inset_um: -800,
    fast_turn_lag_um: 1_600,
    search_clothoid_turns: false,
    fast_clothoid_turns: false,
    search_continuous_turns: true,
    fast_continuous_turns: true,
    fast_ramp_corrections: false,
    dropout_guard_permille: 0,
    guarded_sprint_speed: 0,
    align_um: 31_000,
    edge_at_front_um: 16_000,
    fast_edge_at_front_um: 8_000,
    edge_at_wall_end_um: 39_000,
    edge_at_wall_start_um: 51_000,
    posture_gap: 12,
    posture_gap_us: 0,
    yaw_half_period_us: 46_200,
    reserve_ms: 60_000,
    fast_runs: 1,
    time_limit_ms: 900_000,
};

/// The receivers' codes for walls seen square on from the centre line: a
/// side wall at the centred distance ([`SIDE_NEAR`]), a front wall within
/// the cell ([`FRONT_WALL`]), the diagonals quiet.
pub fn codes(walls: Walls) -> [u8; SENSORS] {
    let side = |wall: bool| if wall { SIDE_NEAR } else { SIDE_NONE };
    let front = if walls.front { FRONT_WALL } else { 0 };
    [side(walls.left), 0, front, 0, side(walls.right)]
}

/// A board whose timers fire on a tick clock and whose step pulses are
/// only counted.
#[derive(Debug)]
pub struct MockBoard {
    /// Net step pulses per motor (left, right): forward +1, back −1.
    pub steps: [i64; 2],
    /// When each motor's timer is due, in ticks since power-up.
    pub due: [Option<u64>; 2],
    /// The setting each receiver fires at next.
    pub settings: [u8; SENSORS],
    now: u64,
    ticks_per_ms: u64,
}

impl MockBoard {
    /// A board at power-up with a `timer_hz` timer clock.
    pub fn new(timer_hz: u32) -> MockBoard {
        MockBoard {
            steps: [0; 2],
            due: [None; 2],
            settings: [0; SENSORS],
            now: 0,
            ticks_per_ms: (timer_hz as u64 / 1000).max(1),
        }
    }

    /// What the receivers detect at the settings asked for, with `walls`
    /// seen as [`codes`] gives them.
    pub fn receivers(&self, walls: Walls) -> [bool; SENSORS] {
        self.detect(codes(walls))
    }

    /// What the receivers detect at the settings asked for, when each
    /// would report the levels of its code in `codes`.
    pub fn detect(&self, codes: [u8; SENSORS]) -> [bool; SENSORS] {
        core::array::from_fn(|i| codes[i] >> self.settings[i] & 1 != 0)
    }

    /// Ticks since power-up.
    pub fn now(&self) -> u64 {
        self.now
    }

    /// Moves the clock on to the motor timer due first and fires its
    /// interrupt; false when no timer is armed.
    pub fn fire_next(&mut self, fw: &mut Firmware) -> bool {
        let next = [Motor::Left, Motor::Right]
            .into_iter()
            .filter_map(|m| self.due[m as usize].map(|t| (t, m)))
            .min_by_key(|&(t, _)| t);
        let Some((t, motor)) = next else {
            return false;
        };
        self.now = t;
        self.due[motor as usize] = None;
        fw.on_timer(motor, self);
        true
    }
}

impl Board for MockBoard {
    fn pulse(&mut self, motor: Motor, forward: bool) {
        self.steps[motor as usize] += if forward { 1 } else { -1 };
    }

    fn arm(&mut self, motor: Motor, counts: Option<u32>) {
        self.due[motor as usize] = counts.map(|c| self.now + c.max(1) as u64);
    }

    fn millis(&self) -> u32 {
        (self.now / self.ticks_per_ms) as u32
    }

    fn ir_settings(&mut self, settings: [u8; SENSORS]) {
        self.settings = settings;
    }
}
