//! Paced mode: consecutive deadline misses, and whom a run that fails on
//! them is blamed on. Each missed tick of the streak is classed when it is
//! missed, from what the scheduler knows then: released after its own
//! deadline had passed → the scheduler itself was late (starved of the
//! CPU), not a node; else no estimate in time → the estimator (a silent
//! estimator starves the controller too); else → the controller. The
//! streak is blamed on the class most of its ticks fell in.

use super::{RunError, TickTiming, Watch};
use crate::transport::monotonic_ns;

/// Who a missed tick is blamed on, as the streak counts it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Culprit {
    Scheduler,
    Estimator,
    Controller,
}

/// The streak of misses so far.
#[derive(Default)]
pub struct Misses {
    commands: u64,
    by_culprit: [u64; 3],
    first_release_ns: u64,
    worst_release_late_ns: u64,
}

impl Misses {
    /// Count tick `k`'s outcome (`budget_ns`: the deadline after the
    /// scheduled release); Err once the streak reaches `limit` or has
    /// lasted longer than the peer timeout.
    pub fn count(&mut self, k: u64, t: &TickTiming, budget_ns: u64, limit: u64, watch: &Watch<'_>) -> Result<(), RunError> {
        if !t.missed {
            *self = Self::default();
            return Ok(());
        }
        if self.commands == 0 {
            self.first_release_ns = t.release_mono_ns;
        }
        self.commands += 1;
        let culprit = match () {
            _ if t.release_jitter_ns >= budget_ns => Culprit::Scheduler,
            _ if t.estimate_missing => Culprit::Estimator,
            _ => Culprit::Controller,
        };
        self.by_culprit[culprit as usize] += 1;
        self.worst_release_late_ns = self.worst_release_late_ns.max(t.release_jitter_ns);
        let (peer, why) = self.blame();
        if self.commands >= limit {
            return Err(RunError::Missed { peer, misses: self.commands, tick: k, why });
        }
        if monotonic_ns().saturating_sub(self.first_release_ns) > watch.peer_timeout.as_nanos() as u64 {
            return Err(RunError::Silent { peer, seconds: watch.peer_timeout.as_secs_f64(), tick: k });
        }
        Ok(())
    }

    /// The streak's culprit and why.
    fn blame(&self) -> (&'static str, String) {
        let [sched, est, ctl] = self.by_culprit;
        let late_ms = self.worst_release_late_ns as f64 * 1e-6;
        if sched >= est.max(ctl) {
            let why = format!(
                "{sched} of them were released after their own deadline (up to {late_ms:.1} ms late): the scheduler was starved of the CPU, not a node too slow (a longer period, --realtime, fewer competing processes; on a VM, CPU steal shows in /proc/stat)"
            );
            ("scheduler", why)
        } else if est >= ctl {
            ("estimator", format!("no estimate arrived in time for {est} of them: it is stuck or too slow"))
        } else {
            ("controller", format!("it is stuck or too slow (releases at most {late_ms:.1} ms late)"))
        }
    }
}
