//! Running a campaign's trials in parallel, whatever their kind: `jobs`
//! worker threads, a progress bar with ETA on a terminal and plain periodic
//! lines otherwise, and SIGINT/SIGTERM (no new trial starts; an interrupted
//! trial is no result). Results come back in the order of `indices`.

use rayon::prelude::*;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

/// What one trial produced.
#[derive(Debug, Clone)]
pub struct TrialOutcome {
    /// Its line of trials.jsonl.
    pub line: String,
    /// Simulated ticks (closed loop) or torque samples (spectrum) it ran.
    pub ticks: u64,
    /// Whether it failed.
    pub failed: bool,
    /// Whether SIGINT/SIGTERM stopped it (it is then no result).
    pub interrupted: bool,
}

/// What a pool run produced.
#[derive(Debug, Clone)]
pub struct PoolRun {
    /// The finished trials' lines, in the order of the indices.
    pub lines: Vec<String>,
    /// Ticks run, interrupted trials included.
    pub ticks: u64,
    /// Wall-clock seconds.
    pub wall_s: f64,
    /// Whether SIGINT/SIGTERM stopped the run before every trial finished.
    pub interrupted: bool,
}

/// Run `trial` for every index on `jobs` threads (at most one per index); `name` labels progress,
/// `unit` names what [`TrialOutcome::ticks`] counts ("ticks", "torque samples").
pub fn run_pool(
    name: &str,
    unit: &str,
    indices: &[u64],
    jobs: usize,
    stop: Option<&AtomicBool>,
    trial: &(dyn Fn(u64) -> TrialOutcome + Sync),
) -> Result<PoolRun, String> {
    // No thread without a trial to run.
    let jobs = jobs.min(indices.len()).max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| format!("cannot start {jobs} worker threads: {e}"))?;
    let bar = crate::progress::bar(indices.len() as u64, &format!("campaign {name}"), true);
    let plain = !std::io::stderr().is_terminal();
    let (done, failed, ticks_run) = (AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0));
    let started = Instant::now();
    let step = (indices.len() as u64 / 10).max(1);
    let results: Vec<Option<String>> = pool.install(|| {
        indices
            .par_iter()
            .map(|&k| {
                if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                    return None;
                }
                let TrialOutcome { line, ticks, failed: bad, interrupted } = trial(k);
                ticks_run.fetch_add(ticks, Ordering::Relaxed);
                if interrupted {
                    return None;
                }
                failed.fetch_add(u64::from(bad), Ordering::Relaxed);
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                bar.inc(1);
                if plain && (n % step == 0 || n == indices.len() as u64) {
                    let s = started.elapsed().as_secs_f64();
                    eprintln!(
                        "campaign {name}: {n}/{} trials, {} failed, {s:.0} s elapsed, {:.0} {unit}/s",
                        indices.len(),
                        failed.load(Ordering::Relaxed),
                        ticks_run.load(Ordering::Relaxed) as f64 / s.max(1e-9)
                    );
                }
                Some(line)
            })
            .collect::<Vec<_>>()
    });
    bar.finish_and_clear();
    let interrupted = results.iter().any(Option::is_none);
    Ok(PoolRun {
        lines: results.into_iter().flatten().collect(),
        ticks: ticks_run.load(Ordering::Relaxed),
        wall_s: started.elapsed().as_secs_f64(),
        interrupted,
    })
}
