//! One period of `bench loop`'s paced part: a bare `clock_nanosleep` loop
//! (half its samples just before the run, half just after), the paced run
//! itself, and what it says about running at that rate here.

use super::BenchLoopRequest;
use crate::commands::run::{execute_partial, Transport};
use crate::commands::CommandError;
use crate::process::realtime;
use crate::run_report::{BlameSummary, Cause, Processes, CAUSES};
use crate::scenario::Scenario;
use crate::scheduler::{bare_release_jitter_ns, Mode, RunError};
use serde::Serialize;

/// A rate runs here when at most this share of its ticks missed its deadline.
pub const MISS_FRACTION_OK: f64 = 0.005;
/// … and at most this share of its ticks fell back to LQR as late solves.
pub const LATE_SOLVE_FRACTION_OK: f64 = 0.01;

/// Lateness percentiles, ns.
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Default)]
pub struct LatenessNs {
    /// Samples.
    pub count: u64,
    /// Median.
    pub p50: u64,
    /// 99th percentile.
    pub p99: u64,
    /// Maximum.
    pub max: u64,
}

/// Scheduler / bare loop.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Ratios {
    /// p50 ratio.
    pub p50: f64,
    /// p99 ratio.
    pub p99: f64,
    /// max ratio.
    pub max: f64,
}

/// One paced run beside its bare loop, at one period.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PacedJitter {
    /// Wall-clock period of the run and of the bare loop, ms.
    pub period_ms: f64,
    /// `inproc` or `ipc`.
    pub transport: String,
    /// Ticks run.
    pub ticks: u64,
    /// The bare `clock_nanosleep(TIMER_ABSTIME)` loop: half its samples
    /// just before the run, half just after.
    pub bare_ns: LatenessNs,
    /// The scheduler's release lateness per tick.
    pub scheduler_ns: LatenessNs,
    /// scheduler / bare, per percentile.
    pub ratio: Ratios,
    /// Commands that missed their deadline.
    pub deadline_misses: u64,
    /// Solves that reached their budget and fell back to LQR.
    pub late_solve_fallbacks: u64,
    /// deadline_misses / ticks.
    pub miss_fraction: f64,
    /// late_solve_fallbacks / ticks.
    pub late_solve_fraction: f64,
    /// The cause that dominated the most missed ticks (null: none missed).
    pub dominant_miss_cause: Option<Cause>,
    /// The cause that dominated the most late-solve fallbacks (null: none).
    pub dominant_late_solve_cause: Option<Cause>,
    /// Whether this rate runs here: `miss_fraction` ≤ [`MISS_FRACTION_OK`]
    /// and `late_solve_fraction` ≤ [`LATE_SOLVE_FRACTION_OK`].
    pub runs_here: bool,
}

/// Nearest-rank percentiles of `v` (sorted here).
pub fn lateness(v: &mut [u64]) -> LatenessNs {
    v.sort_unstable();
    let at = |q: f64| match v.len() {
        0 => 0,
        n => v[((q * n as f64).ceil() as usize).clamp(1, n) - 1],
    };
    LatenessNs { count: v.len() as u64, p50: at(0.5), p99: at(0.99), max: v.last().copied().unwrap_or(0) }
}

fn ratio(a: u64, b: u64) -> f64 {
    a as f64 / (b.max(1)) as f64
}

/// The cause that dominated the most ticks of the missed classes together.
fn dominant_of_misses(b: &BlameSummary) -> Option<Cause> {
    let ticks = |c: Cause| b.missed_late.dominant_ticks.get(c) + b.missed_never.dominant_ticks.get(c);
    let any = b.missed_late.ticks + b.missed_never.ticks > 0;
    CAUSES.iter().copied().filter(|_| any).max_by_key(|c| ticks(*c))
}

/// The node reports of a run's processes, taken so none is left behind.
pub fn take_reports(p: &Processes) -> Vec<(String, realtime::ProcessRealtime)> {
    [("estimator", p.estimator), ("controller", p.controller)]
        .into_iter()
        .filter_map(|(n, pid)| Some((n.to_string(), realtime::take_node_report(pid)?)))
        .collect()
}

/// A bare loop, then one paced run of `scn` over `transport` at
/// `period_ms`, same period and count, then the rest of the bare loop.
pub fn paced(
    scn: &Scenario,
    transport: &Transport,
    period_ms: f64,
    r: &BenchLoopRequest,
    nodes: &mut Vec<(String, realtime::ProcessRealtime)>,
) -> Result<PacedJitter, CommandError> {
    let period_ns = (period_ms * 1e6).round() as u64;
    let mut bare = Vec::new();
    let bare_loop = |samples: u64, bare: &mut Vec<u64>| {
        bare_release_jitter_ns(period_ns, samples as usize, r.stop.as_deref(), bare);
        match r.stop.as_deref().is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed)) {
            true => Err(CommandError::Interrupted(format!("bench loop stopped in the bare loop after {} samples", bare.len()))),
            false => Ok(()),
        }
    };
    // Half the bare samples before the run and half after, so that a change
    // of the machine's load during the run weighs on both alike.
    bare_loop(r.ticks / 2, &mut bare)?;
    let speedup = scn.clock.period_s / (period_ns as f64 * 1e-9);
    let mut jitter = Vec::with_capacity(r.ticks as usize);
    let mut on_tick = |t: &crate::scheduler::TickRecord, _: &_| {
        jitter.push(t.timing.release_jitter_ns);
        Ok::<(), RunError>(())
    };
    let (o, failure) = execute_partial(scn, transport, Mode::Paced { speedup }, r.stop.as_deref(), 0.0, &mut on_tick)?;
    if let Some(e) = failure {
        return Err(e.into());
    }
    bare_loop(r.ticks - r.ticks / 2, &mut bare)?;
    *nodes = take_reports(&o.summary.processes);
    let (bare_ns, scheduler_ns) = (lateness(&mut bare), lateness(&mut jitter));
    let s = &o.summary;
    let ticks = s.ticks.max(1) as f64;
    let (misses, late) = (s.deadline.misses, s.mpc.late_solve_fallbacks);
    let (miss_fraction, late_solve_fraction) = (misses as f64 / ticks, late as f64 / ticks);
    Ok(PacedJitter {
        period_ms,
        transport: transport.name().to_string(),
        ticks: s.ticks,
        bare_ns,
        scheduler_ns,
        ratio: Ratios {
            p50: ratio(scheduler_ns.p50, bare_ns.p50),
            p99: ratio(scheduler_ns.p99, bare_ns.p99),
            max: ratio(scheduler_ns.max, bare_ns.max),
        },
        deadline_misses: misses,
        late_solve_fallbacks: late,
        miss_fraction,
        late_solve_fraction,
        dominant_miss_cause: dominant_of_misses(&s.deadline.blame),
        dominant_late_solve_cause: s.deadline.blame.late_solve.dominant,
        runs_here: miss_fraction <= MISS_FRACTION_OK && late_solve_fraction <= LATE_SOLVE_FRACTION_OK,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles_of_one_to_a_hundred() {
        let mut v: Vec<u64> = (1..=100).rev().collect();
        assert_eq!(lateness(&mut v), LatenessNs { count: 100, p50: 50, p99: 99, max: 100 });
        assert_eq!(lateness(&mut []), LatenessNs::default());
    }
}
