//! Fast runs and the way home: at rest at the start facing out, plan the
//! least-time run; follow a plan move by move, a move ahead; at the goal,
//! plan the way home.

use super::moves::End;
use super::{Firmware, RunState};
use crate::board::Board;
use crate::brain::{Move, Outcome, RouteKind};

impl Firmware<'_> {
    /// [`RunState::FastRun`] and [`RunState::Returning`] at a decision
    /// point: queue the move planned a move ago, plan the next.
    pub(super) fn decide_on_plan(&mut self) {
        if let Some(mv) = self.next_move.take() {
            self.next_move = self.follow_plan();
            let end = self.end_after(self.next_move);
            self.queue_move(mv, end);
        }
    }

    /// The next move of the fast run or the way home.
    pub(super) fn follow_plan(&mut self) -> Option<Move> {
        if self.state == RunState::FastRun {
            let limits = self.limits;
            self.brain.next_fast_move(RouteKind::LeastTime, &limits)
        } else {
            self.brain.next_home_move()
        }
    }

    pub(super) fn end_after(&self, next: Option<Move>) -> End {
        match (next, self.state) {
            (None, _) => End::Stop,
            (Some(_), RunState::FastRun) => End::Turn,
            _ => End::Cruise,
        }
    }

    /// At rest at the start, facing out: a fast run if the search solved
    /// the maze and time allows.
    pub(super) fn next_fast_run<B: Board>(&mut self, hw: &mut B) {
        let ready = self.outcome == Some(Outcome::Solved) && self.facing_out;
        if !ready || self.fast_runs_done >= self.cfg.fast_runs || !self.time_for_a_run(hw) {
            self.state = RunState::Done;
            return;
        }
        self.state = RunState::FastRun;
        self.fast_table = true;
        self.guard_against_dropouts();
        let limits = self.limits;
        if self
            .brain
            .plan_fast_run(RouteKind::LeastTime, &limits)
            .is_none()
        {
            self.state = RunState::Done;
            return;
        }
        self.start_plan(hw);
    }

    /// Guards the fast runs when the side receivers missed more of the
    /// walls the search found than the profile allows
    /// ([`crate::Config::dropout_guard_permille`]).
    pub(super) fn guard_against_dropouts(&mut self) {
        let guard = self.cfg.dropout_guard_permille as u32;
        if guard == 0 || self.guarded || self.wall_reads.0 < crate::Config::GUARD_READS {
            return;
        }
        if self.missed_more_than(guard) {
            self.guarded = true;
            self.cfg.fast_ramp_corrections = false;
            self.cfg.posture_gap_us = 0;
            let f = self.cfg.timer_hz;
            self.idx.fast_sprint = self
                .tables
                .fast
                .index_for(f, self.cfg.guarded_sprint_speed as u32);
        }
    }

    /// Stops the search's sprints once the side receivers have missed more
    /// of the walls the search found than the profile allows: its
    /// straights then cruise at the search speed, and every turn is a
    /// staircase's.
    pub(super) fn guard_search_against_dropouts(&mut self) {
        let guard = self.cfg.dropout_guard_permille as u32;
        if guard > 0
            && self.cfg.search_sprint_speed > 0
            && self.wall_reads.0 >= crate::Config::SEARCH_GUARD_READS
            && self.missed_more_than(guard)
        {
            self.cfg.search_sprint_speed = 0;
            let stair = self.cfg.stair_turn_speed();
            self.idx.search_turn = self.tables.search.index_for(self.cfg.timer_hz, stair);
            self.cfg = self.cfg.stair_turns();
        }
    }

    /// At rest at the goal: plan the way home.
    pub(super) fn go_home<B: Board>(&mut self, hw: &mut B) {
        self.state = RunState::Returning;
        self.fast_table = false;
        self.facing_out = false;
        if self.brain.plan_home().is_none() {
            self.state = RunState::Done;
            return;
        }
        self.start_plan(hw);
    }

    pub(super) fn start_plan<B: Board>(&mut self, hw: &mut B) {
        match self.follow_plan() {
            Some(first) => {
                self.next_move = self.follow_plan();
                let end = self.end_after(self.next_move);
                self.queue_move(first, end);
                self.kick(hw);
            }
            None => self.state = RunState::Done,
        }
    }
}
