//! `finepoint run SCENARIO.toml`: a closed-loop run, its files and its summary.

mod direct;
mod external;
mod files;
mod mode;
mod text;
mod verdict;

pub use direct::{execute_direct, execute_direct_partial};
use external::{failed_at_start, name_external, prepare_external};
pub use files::{create_log, create_mcap, log_end, RunFiles};
pub use mode::{check_mode, PACED_PERIOD_RANGE_S};
pub use verdict::{judge, junit_suite};

use super::CommandError;
use crate::output::OutputDir;
use crate::run_report::{
    controller_law, sensors_summary, FlightModelSummary, InertiaSummary, Latency, Processes, RunStats, RunSummary, TickMetrics,
};
use crate::scenario::{load_scenario_with, Scenario};
pub use crate::scheduler::Transport;
use crate::scheduler::{run_inproc, run_ipc, Mode, RunError, TickRecord};
use finepoint_controller::ControllerKind;
use std::path::PathBuf;

/// What `finepoint run` was asked.
#[derive(Debug, Clone)]
pub struct RunRequest {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Transport.
    pub transport: Transport,
    /// Lockstep or paced.
    pub mode: Mode,
    /// Output directory (default out/<scenario name>).
    pub out: Option<PathBuf>,
    /// Print summary.json instead of the text summary.
    pub json: bool,
    /// Record every message into this log.
    pub record: Option<PathBuf>,
    /// Write every tick's messages, truth and latency into this MCAP file.
    pub mcap: Option<PathBuf>,
    /// Set by SIGINT/SIGTERM (the iceoryx2 transport carries its own in its options).
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// `--set` overrides applied to the scenario file.
    pub overrides: Vec<crate::scenario::Override>,
    /// Write the run's verdict as JUnit XML into this file (`--junit`).
    pub junit: Option<PathBuf>,
    /// `--realtime`: 1 ns timer slack, SCHED_FIFO and mlockall for the
    /// scheduler and the node processes, where permitted (see
    /// [`crate::process::realtime`]); summary.json → `realtime` says what each got.
    pub realtime: bool,
}

/// What a finished tick goes to besides the running statistics (the log
/// writer, trajectory.csv, a test that keeps the ticks): the tick and its
/// metrics, in tick order.
pub type TickSink<'a> = &'a mut dyn FnMut(&TickRecord, &TickMetrics) -> Result<(), RunError>;

/// A run's running statistics and summary (of the ticks finished, when it
/// ended early: see `summary.status`). No tick is kept: each went through
/// the statistics and the sink and was dropped.
pub struct RunOutcome {
    /// The scenario that ran.
    pub scenario: Scenario,
    /// Running statistics (latency histograms, digest, windows).
    pub stats: RunStats,
    /// The summary.
    pub summary: RunSummary,
}

/// A run with every tick kept in memory beside its outcome — for tests and
/// short analyses; memory grows with the run (the CLI streams instead).
pub struct Collected {
    /// The outcome.
    pub run: RunOutcome,
    /// Every finished tick.
    pub records: Vec<TickRecord>,
    /// Its metrics.
    pub metrics: Vec<TickMetrics>,
}

/// A collected run reads like its outcome (`o.summary`, `o.stats`).
impl std::ops::Deref for Collected {
    type Target = RunOutcome;
    fn deref(&self) -> &RunOutcome {
        &self.run
    }
}

/// Run a loaded scenario, keeping every tick (no files written).
pub fn execute(scn: &Scenario, transport: &Transport, mode: Mode) -> Result<Collected, CommandError> {
    let (mut records, mut metrics) = (Vec::new(), Vec::new());
    let run = execute_with(scn, transport, mode, &mut |r, m| {
        records.push(*r);
        metrics.push(*m);
        Ok(())
    })?;
    Ok(Collected { run, records, metrics })
}

/// Run a loaded scenario and summarise it, `on_tick` called for every
/// finished tick (recording); an early end is an error.
pub fn execute_with(
    scn: &Scenario,
    transport: &Transport,
    mode: Mode,
    on_tick: TickSink<'_>,
) -> Result<RunOutcome, CommandError> {
    completed(execute_partial(scn, transport, mode, None, 0.0, on_tick)?)
}

/// The outcome of a run that completed; a failure part-way is the error.
fn completed((o, failure): (RunOutcome, Option<RunError>)) -> Result<RunOutcome, CommandError> {
    match failure {
        None => Ok(o),
        Some(e) => Err(e.into()),
    }
}

/// As [`execute_with`], but a run that fails or is stopped part-way still
/// returns its outcome over the ticks it finished (status "failed" or
/// "interrupted", with the reason), with the failure beside it. Errors
/// before the first tick (a bad request, a node that cannot start) are Err.
/// Ticks at t ≥ `measured_from_s` make the measured window.
pub fn execute_partial(
    scn: &Scenario,
    transport: &Transport,
    mode: Mode,
    stop: Option<&std::sync::atomic::AtomicBool>,
    measured_from_s: f64,
    on_tick: TickSink<'_>,
) -> Result<(RunOutcome, Option<RunError>), CommandError> {
    check_mode(scn, mode)?;
    let mut stats = new_stats(scn, mode, measured_from_s);
    let mut feed = |r: &TickRecord| {
        let m = stats.push(r);
        on_tick(r, &m)
    };
    let (outcome, processes) = match transport {
        Transport::Inproc => (run_inproc(scn, mode, stop, &mut feed)?, Processes::this_process()),
        Transport::Ipc(opts) => {
            let (r, p) = run_ipc(scn, mode, opts, &mut feed)?;
            (r, Processes { scheduler: p.scheduler, estimator: p.estimator, controller: p.controller })
        }
    };
    let mut o = summarise_run(scn, transport.name(), transport.placement(), mode, stats, processes, outcome.failure.as_ref())?;
    name_external(&mut o.summary, transport);
    Ok((o, outcome.failure))
}

/// Empty running statistics for a run of `scn` in `mode`.
fn new_stats(scn: &Scenario, mode: Mode, measured_from_s: f64) -> RunStats {
    let latency = Latency::new(mode.deadline_budget_ns(scn), matches!(mode, Mode::Paced { .. }));
    RunStats::new(scn, measured_from_s, latency)
}

/// The summary of a run's statistics (status "failed" or "interrupted"
/// with the reason when `failure` ended the run early).
fn summarise_run(
    scn: &Scenario,
    transport: &str,
    placement: String,
    mode: Mode,
    stats: RunStats,
    processes: Processes,
    failure: Option<&RunError>,
) -> Result<RunOutcome, CommandError> {
    let flight = scn.flight_model()?;
    let plant_inertia = scn.true_spacecraft()?.inertia_b_kg_m2;
    let controller = match scn.controller.kind {
        ControllerKind::Mpc => "mpc",
        ControllerKind::Lqr => "lqr",
    };
    let mut summary = RunSummary::new(&scn.name, scn.seed, transport, controller, &stats);
    let rows = |m: &nalgebra::Matrix3<f64>| [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]]);
    summary.plant = InertiaSummary { inertia_kg_m2: rows(&plant_inertia) };
    summary.flight_model = FlightModelSummary {
        inertia_kg_m2: rows(&flight.inertia_b_kg_m2),
        torque_limit_nm: flight.torque_limit_nm,
        star_tracker_misalignment_arcsec: scn.flight_model.star_tracker_misalignment_arcsec,
        telescope_misalignment_arcsec: scn.flight_model.telescope_misalignment_arcsec,
        compute_delay_s: scn.timing.compute_delay_s,
    };
    summary.mpc.accept_almost_solved = scn.controller.accept_almost_solved;
    summary.mpc.exact_fast_path = scn.controller.exact_fast_path;
    summary.mpc.solve_time_limit_s = scn.controller.solve_time_limit_s;
    summary.sensors = sensors_summary(scn).map_err(|e| CommandError::Usage(format!("scenario {:?}: {e}", scn.name)))?;
    summary.controller_law = controller_law(scn);
    summary.overrides = scn.overrides().to_vec();
    summary.mode = if matches!(mode, Mode::Paced { .. }) { "paced" } else { "lockstep" }.to_string();
    summary.processes = processes;
    summary.placement = placement;
    if let Some(e) = failure {
        summary.status = if matches!(e, RunError::Interrupted { .. }) { "interrupted" } else { "failed" }.to_string();
        summary.reason = Some(e.to_string());
    }
    Ok(RunOutcome { scenario: scn.clone(), stats, summary })
}

/// Load, run, write trajectory.csv, pointing.svg, summary.json,
/// latency.{hgrm,svg} (and the JUnit file), print; `Ok(false)` when the run
/// completed but failed its verdict (lost its guide star, missed a requirement).
pub fn run(r: &RunRequest) -> Result<bool, CommandError> {
    let started = std::time::Instant::now();
    let scn = load_scenario_with(&r.scenario, &r.overrides)?;
    prepare_external(&scn, &r.transport)?;
    if let Some(path) = &r.junit {
        crate::junit::check_junit_path(path).map_err(CommandError::Usage)?;
    }
    let mcap = match &r.mcap {
        Some(path) => Some(create_mcap(path, &scn, r.transport.name(), r.mode)?),
        None => None,
    };
    let out = OutputDir::create(r.out.clone().unwrap_or_else(|| PathBuf::from("out").join(&scn.name)))?;
    check_mode(&scn, r.mode)?;
    let mut files = RunFiles::create(out, r.record.as_deref(), &scn, r.transport.name(), r.mode)?;
    if let Some(w) = mcap {
        files = files.with_mcap(w);
    }
    let got = crate::process::realtime::apply(r.realtime);
    let progress =
        crate::progress::TickProgress::start(scn.ticks(), &format!("run {}", scn.name), text::shows_progress(&scn, r.mode));
    let ran = execute_partial(&scn, &r.transport, r.mode, r.stop.as_deref(), 0.0, &mut |t, m| {
        progress.tick();
        files.push(t, m)
    });
    progress.finish();
    let (mut o, failure) = match ran {
        Ok(run) => run,
        // Failed before its first tick: the files still say so.
        Err(CommandError::Run(e)) => (failed_at_start(&scn, &r.transport, r.mode, &e)?, Some(e)),
        Err(e) => return Err(e),
    };
    let p = &o.summary.processes;
    let nodes = [("estimator", p.estimator), ("controller", p.controller)];
    o.summary.realtime = crate::process::realtime::summary(r.realtime, got, &nodes);
    let run_failure = judge(&mut o);
    let written = files.finish(&o, log_end(failure.as_ref()))?;
    if r.json {
        let text = serde_json::to_string_pretty(&o.summary).map_err(|e| CommandError::Usage(format!("summary: {e}")))?;
        println!("{text}");
    } else {
        text::print_summary(&o.summary);
    }
    for p in written {
        eprintln!("wrote {}", p.display());
    }
    if let Some(path) = &r.junit {
        let suite = junit_suite(&o, run_failure.as_deref(), started.elapsed().as_secs_f64(), "run");
        eprintln!("wrote {}", suite.write_to(path)?.display());
    }
    for w in &o.summary.warnings {
        eprintln!("warning: {w}");
    }
    match failure {
        None => {
            for c in o.summary.requirements.iter().filter(|c| !c.passed) {
                eprintln!("{}", c.message());
            }
            if let Some(why) = &run_failure {
                eprintln!("run failed: {why}");
            }
            Ok(o.summary.status == "completed")
        }
        Some(e) => {
            match o.summary.tick_reached {
                0 => eprintln!("run {} before its first tick: summary.json says why", o.summary.status),
                t => eprintln!("run {} at tick {t}: the files above hold the ticks before", o.summary.status),
            }
            Err(e.into())
        }
    }
}
