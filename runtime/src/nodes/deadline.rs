//! When the controller node's solve must end, in a paced run: tick k's
//! command is due at t₀ + k·period + deadline (the scheduler's rule, same
//! integers: [`Pace`]), and the solve must end by that less the publish
//! margin. The node is not told t₀: it learns it from the stamps it sees.
//! Each Estimate carries the instant the estimator received tick k's
//! sample; a release is never early and a hop never takes negative time, so
//! every (that instant − k·period) is at least t₀, and the smallest seen so
//! far is t₀ plus the least release lateness and hop of any tick so far
//! (tens of µs here; the margin covers it). A release that comes late
//! therefore leaves its solve that much less time, as it should.

use crate::pace::Pace;
use crate::transport::monotonic_ns;
use finepoint_controller::mpc::SolveClock;

/// CLOCK_MONOTONIC, the time base of every stamp, lent to the MPC.
pub struct MonotonicClock;

impl SolveClock for MonotonicClock {
    fn now_ns(&self) -> u64 {
        monotonic_ns()
    }
}

/// The paced schedule as the controller node knows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SolveDeadline {
    pace: Pace,
    /// The schedule's start as learnt so far, ns (None before the first tick).
    t0_ns: Option<u64>,
}

impl SolveDeadline {
    /// A paced run's schedule, its start not yet seen.
    pub fn new(pace: Pace) -> Self {
        Self { pace, t0_ns: None }
    }

    /// The schedule the node was given.
    pub fn pace(&self) -> Pace {
        self.pace
    }

    /// Learn from tick `tick`'s stamp (`sample_received_ns`: when the
    /// estimator received its sample; 0 when unknown, then `now_ns` stands
    /// in) and return the CLOCK_MONOTONIC instant its solve must end by: the
    /// command's deadline less the publish margin.
    pub fn solve_end_by_ns(&mut self, tick: u64, sample_received_ns: u64, now_ns: u64) -> u64 {
        let seen = if sample_received_ns > 0 { sample_received_ns } else { now_ns };
        let offset = tick.saturating_mul(self.pace.period_ns);
        let t0 = seen.saturating_sub(offset);
        let t0 = *self.t0_ns.insert(self.t0_ns.map_or(t0, |p| p.min(t0)));
        t0.saturating_add(offset).saturating_add(self.pace.deadline_ns).saturating_sub(self.pace.margin_ns)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PACE: Pace = Pace { period_ns: 10_000_000, deadline_ns: 5_000_000, margin_ns: 200_000 };

    #[test]
    fn the_end_is_the_deadline_less_the_margin_on_the_earliest_schedule_seen() {
        let mut d = SolveDeadline::new(PACE);
        let t0 = 1_000_000_000;
        // Tick 0's sample reached the estimator 50 µs after an on-time release.
        assert_eq!(d.solve_end_by_ns(0, t0 + 50_000, 0), t0 + 50_000 + 4_800_000);
        // Tick 1 released 3 ms late: its deadline is still t0 + 15 ms.
        assert_eq!(d.solve_end_by_ns(1, t0 + 13_050_000, 0), t0 + 50_000 + 14_800_000);
        // Tick 2 is seen 20 µs after its release: the schedule moves earlier, never later.
        assert_eq!(d.solve_end_by_ns(2, t0 + 20_020_000, 0), t0 + 20_000 + 24_800_000);
        assert_eq!(d.solve_end_by_ns(3, t0 + 30_500_000, 0), t0 + 20_000 + 34_800_000);
        // No stamp: the node's own reading stands in.
        assert_eq!(d.solve_end_by_ns(4, 0, t0 + 40_010_000), t0 + 10_000 + 44_800_000);
    }
}
