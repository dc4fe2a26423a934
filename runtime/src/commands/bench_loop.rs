//! `finepoint bench loop`: how fast the closed loop runs, and which paced
//! rates this machine can hold.
//!
//! * **Lockstep throughput**: the scenario run for `ticks` ticks over each
//!   transport (`direct` calls, `inproc` threads, `ipc` processes); simulated
//!   ticks per second between the first and the last finished tick (start-up
//!   excluded) and the real-time factor (simulated s / wall s).
//! * **Paced, per period** (`--periods-ms`, in the order given): the
//!   scenario paced at that wall-clock period for `ticks` ticks over one
//!   transport (`--paced-transport`, default ipc): the scheduler's release
//!   lateness per tick (the instant it publishes the sensor sample minus its
//!   intended absolute release instant) beside a bare absolute
//!   `clock_nanosleep` loop ([`crate::scheduler::bare_release_jitter_ns`], cyclictest's
//!   method) measured in the same run with the same period and sample
//!   count, half just before the paced run and half just after — the ratios
//!   scheduler / bare are the figures to quote, single absolute times on
//!   shared cores are noise — and the run's deadline misses and late-solve
//!   fallbacks, each with the cause that dominated it (`deadline.blame` of
//!   the run), and whether the rate runs here ([`paced::MISS_FRACTION_OK`],
//!   [`paced::LATE_SOLVE_FRACTION_OK`]). With `--out` bench_loop.svg plots it.
//!
//! With `--realtime` the process (and the node processes it starts) ask for
//! a 1 ns timer slack, SCHED_FIFO and mlockall first
//! ([`crate::process::realtime`]); the report says what each got.

mod paced;
mod report;

pub use paced::{lateness, LatenessNs, PacedJitter, Ratios, LATE_SOLVE_FRACTION_OK, MISS_FRACTION_OK};
pub use report::{table, write_svg, BenchLoopReport, Throughput};

use super::run::{execute_direct_partial, execute_partial, Transport};
use super::CommandError;
use crate::output::OutputDir;
use crate::process::realtime::{self, RealtimeSummary};
use crate::scenario::{load_scenario_with, parse_overrides, Scenario};
use crate::scheduler::{IpcOptions, Mode, RunError};
use crate::transport::monotonic_ns;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// Allowed `--ticks`.
pub const TICKS_RANGE: (u64, u64) = (10, 1_000_000);
/// Allowed periods of `--periods-ms`.
pub const PERIOD_MS_RANGE: (f64, f64) = (0.05, 1000.0);
/// The most periods one run measures.
pub const MAX_PERIODS: usize = 16;

/// Which transport the paced runs use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PacedTransport {
    /// Threads in this process.
    Inproc,
    /// Node processes over iceoryx2 (the default: what a run uses).
    Ipc,
}

/// What `bench loop` was asked.
#[derive(Debug, Clone)]
pub struct BenchLoopRequest {
    /// Scenario to run.
    pub scenario: PathBuf,
    /// `--set` overrides applied to the scenario file.
    pub overrides: Vec<crate::scenario::Override>,
    /// Ticks per lockstep run, and samples of each paced run and bare loop.
    pub ticks: u64,
    /// Wall-clock periods of the paced runs (and their bare loops), ms.
    pub periods_ms: Vec<f64>,
    /// The transport of the paced runs.
    pub paced_transport: PacedTransport,
    /// Ask for the real-time settings first.
    pub realtime: bool,
    /// Print JSON instead of the table.
    pub json: bool,
    /// Write bench_loop.svg here.
    pub out: Option<PathBuf>,
    /// How the iceoryx2 runs start their nodes.
    pub ipc: IpcOptions,
    /// Set by SIGINT/SIGTERM.
    pub stop: Option<std::sync::Arc<AtomicBool>>,
}

fn check(r: &BenchLoopRequest) -> Result<(), CommandError> {
    let (lo, hi) = TICKS_RANGE;
    if !(lo..=hi).contains(&r.ticks) {
        return Err(CommandError::Usage(format!("`--ticks` = {} is not allowed: {lo} to {hi}", r.ticks)));
    }
    if r.periods_ms.is_empty() || r.periods_ms.len() > MAX_PERIODS {
        return Err(CommandError::Usage(format!("`--periods-ms` needs 1 to {MAX_PERIODS} periods, got {}", r.periods_ms.len())));
    }
    let (lo, hi) = PERIOD_MS_RANGE;
    if let Some(bad) = r.periods_ms.iter().find(|p| !(p.is_finite() && (lo..=hi).contains(*p))) {
        return Err(CommandError::Usage(format!("`--periods-ms` holds {bad}: each period must be {lo} to {hi} ms")));
    }
    Ok(())
}

/// The scenario with `clock.duration_s` set for `ticks` ticks. A paced
/// run measures its releases whatever the nodes do, so deadline misses in
/// a row do not end it (`timing.max_consecutive_misses` = ticks + 1; a
/// `--set` of it wins); the settled window starts at 0 s.
fn load(r: &BenchLoopRequest) -> Result<Scenario, CommandError> {
    let probe = load_scenario_with(&r.scenario, &r.overrides)?;
    let ours = |keys: Vec<String>| parse_overrides(&keys).map_err(CommandError::Usage);
    let mut set = ours(vec![format!("timing.max_consecutive_misses={}", r.ticks + 1), "report.settled_after_s=0".into()])?;
    set.extend(r.overrides.iter().cloned());
    set.extend(ours(vec![format!("clock.duration_s={}", r.ticks as f64 * probe.clock.period_s)])?);
    Ok(load_scenario_with(&r.scenario, &set)?)
}

fn finished(failure: Option<RunError>) -> Result<(), CommandError> {
    match failure {
        None => Ok(()),
        Some(e) => Err(e.into()),
    }
}

/// One lockstep run over `transport` ("direct" when None).
fn throughput(scn: &Scenario, transport: Option<&Transport>, stop: Option<&AtomicBool>) -> Result<Throughput, CommandError> {
    let (mut first_ns, mut last_ns, mut n) = (0u64, 0u64, 0u64);
    let mut on_tick = |_: &_, _: &_| {
        last_ns = monotonic_ns();
        if n == 0 {
            first_ns = last_ns;
        }
        n += 1;
        Ok(())
    };
    let start = monotonic_ns();
    let (o, failure) = match transport {
        None => execute_direct_partial(scn, stop, 0.0, &mut on_tick)?,
        Some(t) => execute_partial(scn, t, Mode::Lockstep, stop, 0.0, &mut on_tick)?,
    };
    let wall_s = (monotonic_ns() - start) as f64 * 1e-9;
    finished(failure)?;
    let ticks_per_s = n.saturating_sub(1) as f64 / ((last_ns - first_ns).max(1) as f64 * 1e-9);
    paced::take_reports(&o.summary.processes);
    Ok(Throughput {
        transport: o.summary.transport.clone(),
        ticks: n,
        wall_s,
        ticks_per_s,
        realtime_factor: ticks_per_s * scn.clock.period_s,
    })
}

/// Measure everything; print nothing.
pub fn measure(r: &BenchLoopRequest) -> Result<BenchLoopReport, CommandError> {
    check(r)?;
    let scn = load(r)?;
    let got = realtime::apply(r.realtime);
    let stop = r.stop.as_deref();
    let ipc = Transport::Ipc(r.ipc.clone());
    let lockstep = vec![
        throughput(&scn, None, stop)?,
        throughput(&scn, Some(&Transport::Inproc), stop)?,
        throughput(&scn, Some(&ipc), stop)?,
    ];
    let transport = match r.paced_transport {
        PacedTransport::Inproc => Transport::Inproc,
        PacedTransport::Ipc => ipc,
    };
    let mut nodes = Vec::new();
    let paced = r.periods_ms.iter().map(|p| paced::paced(&scn, &transport, *p, r, &mut nodes)).collect::<Result<Vec<_>, _>>()?;
    Ok(BenchLoopReport {
        scenario: scn.name.clone(),
        period_s: scn.clock.period_s,
        ticks: r.ticks,
        lockstep,
        paced_transport: transport.name().to_string(),
        paced,
        placement: crate::process::placement(r.ipc.pin),
        realtime: RealtimeSummary { requested: r.realtime, scheduler: got, nodes: nodes.into_iter().collect() },
    })
}

/// `finepoint bench loop`: measure, then print the table or the JSON (and
/// write bench_loop.svg with `--out`).
pub fn run(r: &BenchLoopRequest) -> Result<(), CommandError> {
    let out = r.out.as_ref().map(OutputDir::create).transpose()?;
    let rep = measure(r)?;
    if r.json {
        let text = serde_json::to_string_pretty(&rep).map_err(|e| CommandError::Usage(format!("report: {e}")))?;
        println!("{text}");
    } else {
        print!("{}", table(&rep));
    }
    if let Some(out) = out {
        let fraction = load(r)?.timing.deadline_fraction;
        eprintln!("wrote {}", write_svg(&rep, fraction, &out)?.display());
    }
    Ok(())
}
