//! `finepoint campaign CAMPAIGN.toml` and `finepoint campaign merge`: run a
//! campaign's trials (or a shard of them, or one trial) in parallel, each a
//! closed-loop run through [`super::run::execute`] — or, for `kind =
//! "spectrum"`, a disturbance-spectrum trial ([`super::disturbances`]) —
//! and write the campaign outputs; merge shard outputs of either kind into
//! the unsharded result.

mod rerun;
mod trial;
mod verdict;

use super::run::Transport;
use super::CommandError;
pub use crate::campaign::parse_pass_rate;
use crate::campaign::{check_out, collect_shards, run_pool, write_outputs, Kind, Manifest, Plan, TrialOutcome, Work};
use crate::disturbance_campaign::merge_spectrum;
use crate::output::OutputDir;
use crate::scheduler::RunError;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;
use trial::{run_trial, TrialRun};

use verdict::{junit_suite, passes, print_summary};

/// How a trial's estimator and controller are connected.
#[derive(Debug, Clone)]
pub enum TrialTransport {
    /// Called directly on the scheduler's thread (no hand-offs; the same digest).
    Direct,
    /// Over a run transport: threads (`inproc`) or iceoryx2 processes (`ipc`).
    Nodes(Transport),
}

/// What `finepoint campaign` was asked.
#[derive(Debug, Clone)]
pub struct CampaignRequest {
    /// The campaign file.
    pub file: PathBuf,
    /// Trials per level (default: the file's `trials_per_level`).
    pub trials: Option<u64>,
    /// Trials run at once (default: the machine's CPUs).
    pub jobs: Option<usize>,
    /// Run only trials with index mod n = i.
    pub shard: Option<(u64, u64)>,
    /// Run only this global trial, and write its full run outputs.
    pub trial: Option<u64>,
    /// How each trial's estimator and controller are connected.
    pub transport: TrialTransport,
    /// Output directory (default out/campaign-<name>).
    pub out: Option<PathBuf>,
    /// With `trial`: record every message of the trial into this log.
    pub record: Option<PathBuf>,
    /// Set by SIGINT/SIGTERM: no new trial starts, running ones stop, the
    /// finished ones are written.
    pub stop: Option<std::sync::Arc<AtomicBool>>,
    /// `--set` overrides of the base scenario.
    pub overrides: Vec<crate::scenario::Override>,
    /// Write the verdict as JUnit XML into this file (one case per trial).
    pub junit: Option<PathBuf>,
    /// Pass when every level's pass fraction is at least this (default: every trial passes).
    pub require_pass_rate: Option<f64>,
}

/// Parse `--shard i/n`.
pub fn parse_shard(text: &str) -> Result<(u64, u64), String> {
    let bad = || format!("`--shard {text}`: expected i/n with 0 ≤ i < n, e.g. 0/4");
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n): (u64, u64) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The most `--jobs` a campaign takes per CPU: more only adds threads
/// that wait (each trial is a closed loop that keeps a core busy) and
/// slows the stop on SIGINT/SIGTERM.
pub const MAX_JOBS_PER_CPU: usize = 64;

/// The trials run at once: `--jobs` (default: the machine's CPUs), refused
/// at 0 or above [`MAX_JOBS_PER_CPU`] × CPUs, and capped at the `to_run`
/// trials (no thread without a trial).
pub fn campaign_jobs(requested: Option<usize>, to_run: u64) -> Result<usize, CommandError> {
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    let bound = MAX_JOBS_PER_CPU * cpus;
    let jobs = requested.unwrap_or(cpus);
    if jobs == 0 || jobs > bound {
        return Err(CommandError::Usage(format!(
            "`--jobs` = {jobs} is not allowed: 1 to {bound} ({MAX_JOBS_PER_CPU} × the {cpus} CPUs here); the default is one per CPU"
        )));
    }
    Ok(jobs.min(usize::try_from(to_run).unwrap_or(usize::MAX)).max(1))
}

/// Run the campaign (or its shard, or one trial); `Ok(false)` when a trial failed.
pub fn run(r: &CampaignRequest) -> Result<bool, CommandError> {
    let started = Instant::now();
    let plan = Plan::load_with(&r.file, r.trials, &r.overrides)?;
    if let Some(path) = &r.junit {
        crate::junit::check_junit_path(path).map_err(CommandError::Usage)?;
    }
    let stop = r.stop.as_deref();
    let root = r.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("campaign-{}", plan.file.name)));
    let (plan, in_campaign_outputs) = match r.trial {
        Some(_) => rerun::plan_of_trial(plan, &root, &r.file, r.trials, &r.overrides)?,
        None => (plan, false),
    };
    let total = plan.trials();
    let out = OutputDir::create(&root)?;
    let to_run = match (r.trial, r.shard) {
        (Some(_), _) => 1,
        (None, Some((i, n))) => (total - i.min(total)).div_ceil(n),
        (None, None) => total,
    };
    let jobs = campaign_jobs(r.jobs, to_run)?;
    if plan.file.kind == Kind::Spectrum {
        if r.junit.is_some() || r.require_pass_rate.is_some() {
            return Err(CommandError::Usage(
                "`--junit` and `--require-pass-rate` judge closed-loop trials: a kind = \"spectrum\" campaign has its own study check".into(),
            ));
        }
        let ask = super::disturbances::SpectrumAsk {
            jobs,
            shard: r.shard,
            trial: r.trial,
            record: r.record.is_some(),
            in_campaign_outputs,
        };
        return super::disturbances::run_spectrum_campaign(&plan, &root, &out, &ask, stop);
    }
    if r.record.is_some() && r.trial.is_none() {
        return Err(CommandError::Usage("`--record` records one trial: give `--trial K`".into()));
    }
    if let Some(k) = r.trial {
        if r.shard.is_some() {
            return Err(CommandError::Usage("`--trial` reruns one trial: it does not take `--shard`".into()));
        }
        if k >= total {
            return Err(CommandError::Usage(format!("`--trial {k}`: the campaign has trials 0..{}", total - 1)));
        }
        let started = Instant::now();
        let dir = root.join(format!("trial-{k}"));
        let run = run_trial(&plan, k, &r.transport, stop, Some(&dir), r.record.as_deref());
        let (rec, ticks) = (&run.rec, run.ticks);
        let line = serde_json::to_string(rec).expect("trial records serialise");
        if !run.interrupted {
            // Beside the campaign's own outputs the line goes into the
            // trial's directory: the campaign's trials.jsonl stays whole.
            let line_out = if in_campaign_outputs { OutputDir::create(&dir)? } else { out.clone() };
            line_out.write_bytes("trials.jsonl", format!("{line}\n").as_bytes())?;
        }
        for p in &run.written {
            eprintln!("wrote {}", p.display());
        }
        let wall = started.elapsed().as_secs_f64();
        println!(
            "{}: {} ({}), {ticks} ticks in {wall:.2} s ({:.0} ticks/s)",
            trial::trial_description(&plan, k),
            rec.status,
            rec.reason.as_deref().unwrap_or("ok"),
            ticks as f64 / wall.max(1e-9)
        );
        println!("{line}");
        if let Some(path) = &r.junit {
            let suite = junit_suite(&plan.file.name, std::slice::from_ref(&line), &[(k, wall)].into(), wall);
            eprintln!("wrote {}", suite.write_to(path)?.display());
        }
        if run.interrupted {
            return Err(CommandError::Run(RunError::Interrupted { tick: ticks }));
        }
        return Ok(!rec.failed());
    }
    let indices: Vec<u64> = match r.shard {
        Some((i, n)) => (0..total).filter(|k| k % n == i).collect(),
        None => (0..total).collect(),
    };
    let times_s = std::sync::Mutex::new(std::collections::BTreeMap::new());
    let trial = |k: u64| {
        let t0 = Instant::now();
        let TrialRun { rec, ticks, interrupted, .. } = run_trial(&plan, k, &r.transport, stop, None, None);
        times_s.lock().expect("no trial panics holding it").insert(k, t0.elapsed().as_secs_f64());
        TrialOutcome {
            line: serde_json::to_string(&rec).expect("trial records serialise"),
            ticks,
            failed: rec.failed(),
            interrupted,
        }
    };
    let pool = run_pool(&plan.file.name, "ticks", &indices, jobs, stop, &trial).map_err(CommandError::Usage)?;
    let (interrupted, results) = (pool.interrupted, pool.lines);
    let work = Work { trials: results.len() as u64, ticks: pool.ticks, wall_s: pool.wall_s, jobs };
    let manifest = Manifest {
        campaign: plan.file.name.clone(),
        kind: Kind::ClosedLoop,
        spectrum: None,
        digest: plan.digest.clone(),
        trials: total,
        shard: r.shard.map(|(i, n)| [i, n]),
        levels: plan.levels.iter().map(|l| l.info.clone()).collect(),
        work,
        interrupted_after: interrupted.then_some(results.len() as u64),
        plan: Some(plan.source()?),
        trials_sha256: None,
    };
    let summary = write_outputs(&out, &manifest, &results)?;
    print_summary(&summary, &work, &[]);
    eprintln!("wrote {}/{{trials.jsonl,summary.json,summary.csv,summary.svg,campaign.json}}", root.display());
    if let Some(path) = &r.junit {
        let times_s = times_s.into_inner().expect("no trial panics holding it");
        let suite = junit_suite(&plan.file.name, &results, &times_s, started.elapsed().as_secs_f64());
        eprintln!("wrote {}", suite.write_to(path)?.display());
    }
    if interrupted {
        eprintln!(
            "campaign interrupted: {} of {} trials finished and are in the outputs above (campaign.json says so; `campaign merge` refuses it)",
            results.len(),
            indices.len()
        );
        return Err(CommandError::Interrupted(format!(
            "{} of {} trials finished and are written in {}",
            results.len(),
            indices.len(),
            root.display()
        )));
    }
    Ok(passes(&summary, r.require_pass_rate))
}

/// Merge shard directories into `out`; `Ok(false)` when a trial failed.
pub fn run_merge(dirs: &[PathBuf], out: &Path) -> Result<bool, CommandError> {
    check_out(dirs, out).map_err(crate::campaign::CampaignError::from)?;
    let shards = collect_shards(dirs)?;
    if shards.manifest.kind == Kind::Spectrum {
        let (summary, _) = merge_spectrum(&shards, &OutputDir::create(out)?)?;
        print!("{}", summary.text());
        eprintln!("merged {} spectrum shards into {}", dirs.len(), out.display());
        return Ok(summary.failed == 0);
    }
    let summary = write_outputs(&OutputDir::create(out)?, &shards.manifest, &shards.lines)?;
    let m: Manifest = serde_json::from_str(
        &std::fs::read_to_string(out.join("campaign.json"))
            .map_err(|e| CommandError::Usage(format!("cannot read back {}: {e}", out.join("campaign.json").display())))?,
    )
    .map_err(|e| CommandError::Usage(format!("{}: {e}", out.join("campaign.json").display())))?;
    print_summary(&summary, &m.work, &shards.work);
    eprintln!("merged {} shards into {}", dirs.len(), out.display());
    Ok(summary.failed == 0)
}
