//! A run with the estimator and controller called directly on the
//! scheduler's thread (campaigns' `--transport direct`).

use super::{check_mode, completed, new_stats, summarise_run, RunOutcome, TickSink};
use crate::commands::CommandError;
use crate::run_report::Processes;
use crate::scenario::Scenario;
use crate::scheduler::{Mode, RunError};

/// As [`execute_with`] (lockstep), with the estimator and controller called
/// directly on the scheduler's thread ([`crate::campaign::run_direct`]): the
/// same node code and digest, no thread hand-offs. Campaigns use it.
pub fn execute_direct(scn: &Scenario) -> Result<RunOutcome, CommandError> {
    completed(execute_direct_partial(scn, None, 0.0, &mut |_, _| Ok(()))?)
}

/// As [`execute_partial`] (lockstep) with the nodes called directly
/// ([`execute_direct`]).
pub fn execute_direct_partial(
    scn: &Scenario,
    stop: Option<&std::sync::atomic::AtomicBool>,
    measured_from_s: f64,
    on_tick: TickSink<'_>,
) -> Result<(RunOutcome, Option<RunError>), CommandError> {
    check_mode(scn, Mode::Lockstep)?;
    let mut stats = new_stats(scn, Mode::Lockstep, measured_from_s);
    let outcome = crate::campaign::run_direct(scn, stop, &mut |r| {
        let m = stats.push(r);
        on_tick(r, &m)
    })?;
    let placement = "direct calls on the scheduler's thread".to_string();
    let o = summarise_run(scn, "direct", placement, Mode::Lockstep, stats, Processes::this_process(), outcome.failure.as_ref())?;
    Ok((o, outcome.failure))
}
