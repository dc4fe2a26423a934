//! Running a spectrum campaign (or its shard, or one trial) through the
//! campaign pool, and merging its shards: every trial's spectra are folded
//! into the tracked envelopes as it finishes (memory stays flat in the
//! number of trials), and the outputs are written by [`write_outputs`].

use super::envelope::TrackedEnvelopes;
use super::kind::{SpectrumPlan, SpectrumRecord};
use super::report::{write_outputs, write_spectrum_csv};
use super::summary::Summary;
use crate::campaign::{run_pool, CampaignError, Manifest, Plan, Shards, TrialOutcome, Work};
use crate::output::OutputDir;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Mutex;

/// What a spectrum campaign run wrote.
#[derive(Debug, Clone)]
pub struct SpectrumRun {
    /// Its summary.
    pub summary: Summary,
    /// The files written.
    pub written: Vec<PathBuf>,
    /// Trials finished.
    pub finished: u64,
    /// Trials this run was to run.
    pub of: u64,
    /// What was run and how long it took.
    pub work: Work,
    /// Whether SIGINT/SIGTERM stopped it (the outputs hold the finished trials).
    pub interrupted: bool,
}

/// Run `plan` (kind spectrum), or its shard `(i, n)`, on `jobs` threads and
/// write the outputs into `out`. Stopped before any trial finished: `Ok(None)`,
/// nothing written.
pub fn run_spectrum(
    plan: &Plan,
    out: &OutputDir,
    jobs: usize,
    shard: Option<(u64, u64)>,
    stop: Option<&AtomicBool>,
) -> Result<Option<SpectrumRun>, CampaignError> {
    let sp = SpectrumPlan::new(plan);
    let indices: Vec<u64> = match shard {
        Some((i, n)) => (0..plan.trials()).filter(|k| k % n == i).collect(),
        None => (0..plan.trials()).collect(),
    };
    let env = Mutex::new(sp.envelopes());
    let trial = |k: u64| {
        let t = sp.run_trial(k, stop);
        if let (false, Some(r)) = (t.record.failed(), &t.result) {
            env.lock().expect("no trial panics holding the envelopes").add(k, &r.spectra);
        }
        TrialOutcome {
            line: serde_json::to_string(&t.record).expect("trial records serialise"),
            ticks: t.result.as_ref().map_or(0, |r| r.samples as u64),
            failed: t.record.failed(),
            interrupted: t.interrupted,
        }
    };
    let run = run_pool(&plan.file.name, "torque samples", &indices, jobs, stop, &trial).map_err(CampaignError::Usage)?;
    if run.lines.is_empty() && run.interrupted {
        return Ok(None);
    }
    let work = Work { trials: run.lines.len() as u64, ticks: run.ticks, wall_s: run.wall_s, jobs };
    let finished = run.lines.len() as u64;
    let manifest = Manifest {
        plan: Some(plan.source()?),
        ..sp.manifest_for(shard.map(|(i, n)| [i, n]), work, run.interrupted.then_some(finished))
    };
    let env = env.into_inner().expect("no trial panics holding the envelopes");
    let (summary, written) = write_outputs(out, &manifest, &run.lines, &env)?;
    Ok(Some(SpectrumRun { summary, written, finished, of: indices.len() as u64, work, interrupted: run.interrupted }))
}

/// Rerun trial `k` alone: its line, and its own spectra (on its own grid)
/// as `dir`/spectrum.csv when it succeeded. `None` when stopped.
pub fn run_spectrum_trial(
    plan: &Plan,
    k: u64,
    dir: &OutputDir,
    stop: Option<&AtomicBool>,
) -> Result<Option<(SpectrumRecord, u64, Vec<PathBuf>)>, CampaignError> {
    let t = SpectrumPlan::new(plan).run_trial(k, stop);
    if t.interrupted {
        return Ok(None);
    }
    let mut written = vec![];
    let samples = t.result.as_ref().map_or(0, |r| r.samples as u64);
    if let (false, Some(r)) = (t.record.failed(), &t.result) {
        let mut own = TrackedEnvelopes::zero(r.spectra.total.df_hz, r.spectra.total.asd.len());
        own.add(k, &r.spectra);
        written.push(write_spectrum_csv(dir, &own)?);
    }
    Ok(Some((t.record, samples, written)))
}

/// Write merged spectrum shards into `out`: the shards' envelopes folded
/// together (exact: see [`TrackedEnvelopes`]) beside their trial lines.
pub fn merge_spectrum(shards: &Shards, out: &OutputDir) -> Result<(Summary, Vec<PathBuf>), CampaignError> {
    let mut env: Option<TrackedEnvelopes> = None;
    for dir in &shards.dirs {
        let path = dir.join("envelope.bin");
        let bytes = std::fs::read(&path).map_err(|source| CampaignError::Read { path: path.clone(), source })?;
        let e = TrackedEnvelopes::from_bytes(&bytes, &path).map_err(CampaignError::Usage)?;
        match &mut env {
            None => env = Some(e),
            Some(acc) => acc.merge(&e).map_err(|m| CampaignError::Usage(format!("{}: {m}", path.display())))?,
        }
    }
    let env = env.ok_or_else(|| CampaignError::Usage("nothing to merge".into()))?;
    write_outputs(out, &shards.manifest, &shards.lines, &env)
}
