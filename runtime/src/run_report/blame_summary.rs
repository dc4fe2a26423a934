//! The blame of a run's late and missed ticks, by class
//! (summary.json → `deadline.blame`): per cause, how many ticks it
//! dominated and the time it took in total, and the class's dominant
//! cause — the one that dominated the most ticks.

use super::blame::{Cause, MissClass, TickBlame, CAUSES};
use serde::Serialize;

/// One number per cause.
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Eq, Default)]
pub struct PerCause {
    /// The scheduler's release lateness.
    pub release: u64,
    /// Hops between the processes.
    pub transport: u64,
    /// The estimator's compute and backlog.
    pub estimator: u64,
    /// The controller's compute and backlog.
    pub controller: u64,
}

impl PerCause {
    fn get_mut(&mut self, c: Cause) -> &mut u64 {
        match c {
            Cause::Release => &mut self.release,
            Cause::Transport => &mut self.transport,
            Cause::Estimator => &mut self.estimator,
            Cause::Controller => &mut self.controller,
        }
    }

    /// The value for `c`.
    pub fn get(&self, c: Cause) -> u64 {
        match c {
            Cause::Release => self.release,
            Cause::Transport => self.transport,
            Cause::Estimator => self.estimator,
            Cause::Controller => self.controller,
        }
    }
}

/// The blame of one class of late tick.
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct ClassBlame {
    /// Ticks of the class.
    pub ticks: u64,
    /// The cause that dominated the most of them (ties: the larger total;
    /// null without ticks).
    pub dominant: Option<Cause>,
    /// Ticks each cause dominated.
    pub dominant_ticks: PerCause,
    /// Time each cause took over the class's ticks, ns.
    pub total_ns: PerCause,
}

impl ClassBlame {
    fn add(&mut self, b: &TickBlame) {
        self.ticks += 1;
        *self.dominant_ticks.get_mut(b.dominant()) += 1;
        for (c, ns) in CAUSES.iter().zip(b.ns) {
            *self.total_ns.get_mut(*c) += ns;
        }
        let key = |c: &Cause| (self.dominant_ticks.get(*c), self.total_ns.get(*c));
        self.dominant = CAUSES.iter().copied().max_by_key(key);
    }
}

/// The blame by class (summary.json → `deadline.blame`).
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct BlameSummary {
    /// Late-solve fallbacks: the command came in time, its solve reached its budget.
    pub late_solve: ClassBlame,
    /// Misses whose command arrived late.
    pub missed_late: ClassBlame,
    /// Misses whose command never arrived.
    pub missed_never: ClassBlame,
}

impl BlameSummary {
    /// Count one late or missed tick.
    pub fn add(&mut self, b: &TickBlame) {
        match b.class {
            MissClass::LateSolve => self.late_solve.add(b),
            MissClass::MissedLate => self.missed_late.add(b),
            MissClass::MissedNever => self.missed_never.add(b),
        }
    }

    /// The classes with ticks, as (name, blame), in the order above.
    pub fn classes(&self) -> impl Iterator<Item = (&'static str, &ClassBlame)> {
        [
            ("late-solve fallbacks", &self.late_solve),
            ("missed, arrived late", &self.missed_late),
            ("missed, never arrived", &self.missed_never),
        ]
        .into_iter()
        .filter(|(_, c)| c.ticks > 0)
    }
}
