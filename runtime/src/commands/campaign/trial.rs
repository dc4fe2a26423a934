//! One closed-loop trial of a campaign: drawn from the plan, run over its
//! transport (its own run files with `--trial K`), and turned into its line
//! of trials.jsonl — or into no result when SIGINT/SIGTERM stopped it.

use super::super::run::{execute_direct_partial, execute_partial, judge, log_end, RunFiles};
use super::super::CommandError;
use super::TrialTransport;
use crate::campaign::{draw_trial, Plan, TrialMetrics, TrialRecord};
use crate::output::OutputDir;
use crate::run_report::{requirements_failure, TickMetrics};
use crate::scheduler::{Mode, RunError, TickRecord};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

fn transport_name(t: &TrialTransport) -> &'static str {
    match t {
        TrialTransport::Direct => "direct",
        TrialTransport::Nodes(t) => t.name(),
    }
}

/// "campaign NAME, trial K of N, level L (key = value, …)": which trial of
/// which sweep level a run is.
pub(super) fn trial_description(plan: &Plan, index: u64) -> String {
    let level = plan.level_of(index);
    let set: Vec<String> = plan.levels[level].info.set_values().map(|(k, v)| format!("{k} = {v}")).collect();
    let at = if set.is_empty() { String::new() } else { format!(" ({})", set.join(", ")) };
    format!("campaign {}, trial {index} of {}, level {level}{at}", plan.file.name, plan.trials())
}

/// What one trial's run produced.
pub(super) struct TrialRun {
    /// Its line of trials.jsonl.
    pub(super) rec: TrialRecord,
    /// Ticks it ran.
    pub(super) ticks: u64,
    /// Files written into the trial's own directory (`--trial K`).
    pub(super) written: Vec<PathBuf>,
    /// Whether SIGINT/SIGTERM stopped it (it is then no result).
    pub(super) interrupted: bool,
}

/// Run trial `index`; with `files_in` also write its full run outputs
/// there as it runs (and its log at `record`).
pub(super) fn run_trial(
    plan: &Plan,
    index: u64,
    transport: &TrialTransport,
    stop: Option<&AtomicBool>,
    files_in: Option<&Path>,
    record: Option<&Path>,
) -> TrialRun {
    let level = plan.level_of(index);
    let mut rec = TrialRecord::pending(index, level, &plan.levels[level].info);
    let failed = |mut rec: TrialRecord, reason: String| {
        rec.reason = Some(reason);
        TrialRun { rec, ticks: 0, written: vec![], interrupted: false }
    };
    let level_scn = match &plan.levels[level].scenario {
        Ok(s) => s,
        Err(reason) => return failed(rec, reason.clone()),
    };
    let (mut scn, dispersed) = draw_trial(plan, level_scn, index);
    // The campaign measures after warmup_s: so do the trial's settled
    // figures (and the requirements on them), here and in a `--trial` rerun.
    scn.report.settled_after_s = plan.warmup_s();
    scn.description = trial_description(plan, index);
    if files_in.is_some() {
        // A rerun's own outputs name the trial, not the base scenario.
        scn.name = format!("{}-trial-{index}", plan.file.name);
    }
    rec.seed = scn.seed;
    rec.dispersed = Some(dispersed);
    if let Err(e) = scn.validate() {
        return failed(rec, format!("invalid dispersion: {e}"));
    }
    let mut files = match files_in {
        None => None,
        Some(dir) => {
            let made = OutputDir::create(dir)
                .map_err(CommandError::from)
                .and_then(|d| RunFiles::create(d, record, &scn, transport_name(transport), Mode::Lockstep));
            match made {
                Ok(f) => Some(f),
                Err(e) => return failed(rec, e.to_string()),
            }
        }
    };
    let mut on_tick = |t: &TickRecord, m: &TickMetrics| files.as_mut().map_or(Ok(()), |f| f.push(t, m));
    let warmup_s = plan.warmup_s();
    let run = match transport {
        TrialTransport::Direct => execute_direct_partial(&scn, stop, warmup_s, &mut on_tick),
        TrialTransport::Nodes(t) => execute_partial(&scn, t, Mode::Lockstep, stop, warmup_s, &mut on_tick),
    };
    // Stopped by SIGINT/SIGTERM, whatever the run then reports (a stop
    // during the nodes' start-up, a node that the signal took down too):
    // no result, and no failed line.
    let stopped = |e: &RunError| matches!(e, RunError::Interrupted { .. }) || stop.is_some_and(|s| s.load(Ordering::SeqCst));
    let (mut o, failure) = match run {
        Err(CommandError::Run(e)) if stopped(&e) => {
            rec.reason = Some(format!("run failed: {e}"));
            return TrialRun { rec, ticks: 0, written: vec![], interrupted: true };
        }
        Err(e) => return failed(rec, format!("run failed: {e}")),
        Ok(r) => r,
    };
    // The verdict `run` gives (guide star, requirements), in the trial's
    // summary.json too; the trial line below states it the same way.
    judge(&mut o);
    let mut written = vec![];
    if let Some(f) = files {
        match f.finish(&o, log_end(failure.as_ref())) {
            Ok(w) => written = w,
            Err(e) => eprintln!("trial {index}: cannot write its run outputs: {e}"),
        }
    }
    if let Some(e) = failure {
        let interrupted = stopped(&e);
        rec.reason = Some(format!("run failed: {e}"));
        return TrialRun { rec, ticks: o.stats.ticks, written, interrupted };
    }
    let m = TrialMetrics::from_stats(&o.stats);
    rec.reason = m.failure(scn.telescope.fov_half_angle_deg);
    if rec.reason.is_none() {
        // The run itself is sound: its requirements judge it.
        rec.requirements = o.summary.requirements.clone();
        rec.reason = requirements_failure(&rec.requirements);
    }
    if rec.reason.is_none() {
        rec.status = "ok".into();
    }
    TrialRun { ticks: m.ticks, rec: TrialRecord { metrics: Some(m), ..rec }, written, interrupted: false }
}
