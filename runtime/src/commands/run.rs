//! `finepoint run SCENARIO.toml`: a closed-loop run, its files and its summary.

use super::CommandError;
use crate::output::OutputDir;
use crate::record::{LogHeader, LogWriter};
use crate::run_report::{
    digest_records, pointing_plot, tick_metrics, trajectory_rows, FlightModelSummary, InertiaSummary, Latency, Processes,
    RunSummary, TickMetrics,
};
use crate::scenario::{load_scenario_with, ApplyCommand, Scenario};
pub use crate::scheduler::Transport;
use crate::scheduler::{run_inproc, run_ipc, DriveOutcome, Mode, RunError, TickRecord};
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
    /// Set by SIGINT/SIGTERM (the iceoryx2 transport carries its own in its options).
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// `--set` overrides applied to the scenario file.
    pub overrides: Vec<crate::scenario::Override>,
}

/// A run's records, metrics, latency and summary (of the ticks finished,
/// when it ended early: see `summary.status`).
pub struct RunOutcome {
    /// The scenario that ran.
    pub scenario: Scenario,
    /// Per tick.
    pub records: Vec<TickRecord>,
    /// Per-tick metrics.
    pub metrics: Vec<TickMetrics>,
    /// Latency histograms.
    pub latency: Latency,
    /// The summary.
    pub summary: RunSummary,
}

/// Run a loaded scenario and summarise it (no files written).
pub fn execute(scn: &Scenario, transport: &Transport, mode: Mode) -> Result<RunOutcome, CommandError> {
    execute_with(scn, transport, mode, &mut |_| Ok(()))
}

/// As [`execute`], with `on_tick` called for every finished tick (recording).
pub fn execute_with(
    scn: &Scenario,
    transport: &Transport,
    mode: Mode,
    on_tick: &mut dyn FnMut(&TickRecord) -> Result<(), RunError>,
) -> Result<RunOutcome, CommandError> {
    match execute_partial(scn, transport, mode, None, on_tick)? {
        (o, None) => Ok(o),
        (_, Some(e)) => Err(e.into()),
    }
}

/// The shortest and longest wall-clock period of a paced tick, s.
pub const PACED_PERIOD_RANGE_S: (f64, f64) = (1e-5, 3600.0);

/// Refuse what `mode` cannot run for `scn`: `at_arrival` outside paced
/// mode (lockstep and direct calls have no arrival times), and a paced
/// speedup whose wall-clock period is outside [`PACED_PERIOD_RANGE_S`].
pub fn check_mode(scn: &Scenario, mode: Mode) -> Result<(), CommandError> {
    if scn.timing.apply_command == ApplyCommand::AtArrival && mode == Mode::Lockstep {
        return Err(CommandError::Usage(format!(
            "scenario {:?}: `timing.apply_command` = \"at_arrival\" needs `--mode paced` (lockstep has no arrival times); use \"after_delay\" or run paced",
            scn.name
        )));
    }
    let Mode::Paced { speedup } = mode else { return Ok(()) };
    let (lo, hi) = PACED_PERIOD_RANGE_S;
    let wall_s = scn.clock.period_s / speedup;
    if !(speedup.is_finite() && speedup > 0.0 && (lo..=hi).contains(&wall_s)) {
        return Err(CommandError::Usage(format!(
            "`--speedup` = {speedup} is not allowed: clock.period_s = {} s would take {wall_s:e} s of wall time per tick; allowed is {lo} s (10 µs) to {hi} s (1 h), i.e. --speedup in [{:.3e}, {:.3e}]",
            scn.clock.period_s,
            scn.clock.period_s / hi,
            scn.clock.period_s / lo
        )));
    }
    Ok(())
}

/// As [`execute_with`], but a run that fails or is stopped part-way still
/// returns its outcome over the ticks it finished (status "failed" or
/// "interrupted", with the reason), with the failure beside it. Errors
/// before the first tick (a bad request, a node that cannot start) are Err.
pub fn execute_partial(
    scn: &Scenario,
    transport: &Transport,
    mode: Mode,
    stop: Option<&std::sync::atomic::AtomicBool>,
    on_tick: &mut dyn FnMut(&TickRecord) -> Result<(), RunError>,
) -> Result<(RunOutcome, Option<RunError>), CommandError> {
    check_mode(scn, mode)?;
    let (outcome, processes) = match transport {
        Transport::Inproc => {
            let pid = std::process::id();
            (run_inproc(scn, mode, stop, on_tick)?, Processes { scheduler: pid, estimator: pid, controller: pid })
        }
        Transport::Ipc(opts) => {
            let (r, p) = run_ipc(scn, mode, opts, on_tick)?;
            (r, Processes { scheduler: p.scheduler, estimator: p.estimator, controller: p.controller })
        }
    };
    let DriveOutcome { records, failure } = outcome;
    let placement = match transport {
        Transport::Inproc => "in-process threads, unpinned".to_string(),
        Transport::Ipc(o) => crate::process::placement(o.pin),
    };
    let o = summarise_run(scn, transport.name(), placement, mode, records, processes, failure.as_ref())?;
    Ok((o, failure))
}

/// As [`execute`] (lockstep), with the estimator and controller called
/// directly on the scheduler's thread ([`crate::campaign::run_direct`]): the
/// same node code and digest, no thread hand-offs. Campaigns use it.
pub fn execute_direct(scn: &Scenario) -> Result<RunOutcome, CommandError> {
    execute_direct_with(scn, &mut |_| Ok(()))
}

/// As [`execute_direct`], with `on_tick` called for every finished tick (recording).
pub fn execute_direct_with(
    scn: &Scenario,
    on_tick: &mut dyn FnMut(&TickRecord) -> Result<(), RunError>,
) -> Result<RunOutcome, CommandError> {
    check_mode(scn, Mode::Lockstep)?;
    let DriveOutcome { records, failure } = crate::campaign::run_direct(scn, on_tick)?;
    if let Some(e) = failure {
        return Err(e.into());
    }
    let pid = std::process::id();
    let processes = Processes { scheduler: pid, estimator: pid, controller: pid };
    summarise_run(scn, "direct", "direct calls on the scheduler's thread".into(), Mode::Lockstep, records, processes, None)
}

/// Metrics, latency and summary of the finished records (status "failed"
/// or "interrupted" with the reason when `failure` ended the run early).
fn summarise_run(
    scn: &Scenario,
    transport: &str,
    placement: String,
    mode: Mode,
    records: Vec<TickRecord>,
    processes: Processes,
    failure: Option<&RunError>,
) -> Result<RunOutcome, CommandError> {
    let flight = scn.flight_model()?;
    let plant_inertia = scn.true_spacecraft()?.inertia_b_kg_m2;
    let q_target = scn.target.attitude();
    let target_n = scn.target.direction_n();
    let metrics: Vec<TickMetrics> = records
        .iter()
        .enumerate()
        .map(|(i, r)| {
            tick_metrics(r, &q_target, &target_n, i.checked_sub(1).map(|j| records[j].truth.disturbance_b_nm), scn.clock.period_s)
        })
        .collect();
    let controller = match scn.controller.kind {
        ControllerKind::Mpc => "mpc",
        ControllerKind::Lqr => "lqr",
    };
    let (paced, budget_ns) = match mode {
        Mode::Lockstep => (false, 0),
        Mode::Paced { speedup } => (true, (scn.clock.period_s / speedup * scn.timing.deadline_fraction * 1e9) as u64),
    };
    let latency = Latency::from_records(&records, budget_ns, paced);
    let mut summary = RunSummary::new(&scn.name, scn.seed, transport, controller, &records, &metrics, digest_records(&records));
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
    summary.mode = if paced { "paced" } else { "lockstep" }.to_string();
    summary.processes = processes;
    summary.placement = placement;
    summary.latency = latency.summary();
    summary.deadline = latency.deadline.clone();
    if let Some(e) = failure {
        summary.status = if matches!(e, RunError::Interrupted { .. }) { "interrupted" } else { "failed" }.to_string();
        summary.reason = Some(e.to_string());
    }
    Ok(RunOutcome { scenario: scn.clone(), records, metrics, latency, summary })
}

fn print_summary(s: &RunSummary) {
    println!(
        "{} — {} ticks, {} controller, {} transport, {} mode, seed {} — {}",
        s.scenario, s.ticks, s.controller, s.transport, s.mode, s.seed, s.status
    );
    println!("  RMS LOS error             {:.4}″ (whole run)   {:.4}″ (after 60 s)", s.rms_los_arcsec, s.rms_los_settled_arcsec);
    println!("  RMS LOS error, every step {:.4}″ (between ticks included)", s.rms_los_substep_arcsec);
    println!("  RMS 3-axis attitude error {:.4}″", s.rms_attitude_3axis_arcsec);
    println!("  LOS knowledge (settled)   {:.4}″ RMS", s.estimator.rms_los_knowledge_settled_arcsec);
    println!("  max |torque command|      {:.3e} N·m", s.max_abs_torque_nm);
    let m = &s.mpc;
    println!(
        "  controller                solved {}  almost {}  fallbacks {}  solve p50 {:.1} µs  p99 {:.1} µs  max {:.1} µs",
        m.solved, m.almost_solved, m.fallbacks, m.solve_us.p50, m.solve_us.p99, m.solve_us.max
    );
    println!(
        "  estimator NEES mean       {:.2} (15 states)  {:.2} (attitude, 3)",
        s.estimator.nees_mean, s.estimator.nees_attitude_mean
    );
    let e = &s.estimator;
    println!(
        "  innovation gate           rejected telescope {}  star tracker {}  (outliers injected {})",
        e.rejected.telescope, e.rejected.star_tracker, e.telescope_outliers_injected
    );
    println!(
        "  processes                 scheduler {}  estimator {}  controller {}",
        s.processes.scheduler, s.processes.estimator, s.processes.controller
    );
    println!("  placement                 {}", s.placement);
    println!("  latency [µs]              {:>10} {:>10} {:>10} {:>10} {:>8}", "p50", "p99", "p99.9", "max", "count");
    for (name, p) in &s.latency {
        let us = |ns: u64| ns as f64 / 1e3;
        println!(
            "    {:<24}{:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>8}",
            name,
            us(p.p50_ns),
            us(p.p99_ns),
            us(p.p999_ns),
            us(p.max_ns),
            p.count
        );
    }
    let d = &s.deadline;
    if d.budget_ns > 0 {
        println!(
            "  deadline                  budget {:.1} µs  misses {}  worst overrun {:.1} µs",
            d.budget_ns as f64 / 1e3,
            d.misses,
            d.worst_overrun_ns as f64 / 1e3
        );
    } else {
        println!("  deadline                  none (lockstep waits for every command)");
    }
    println!("  digest                    {}", s.digest);
}

/// Create the record log of a run of `scn` at `path` (`--record`).
pub fn create_log(path: &std::path::Path, scn: &Scenario, transport: &str, mode: Mode) -> Result<LogWriter, CommandError> {
    let header = LogHeader {
        finepoint_version: env!("CARGO_PKG_VERSION").to_string(),
        scenario_name: scn.name.clone(),
        scenario_toml: toml::to_string(scn).map_err(|e| CommandError::Usage(format!("cannot serialise the scenario: {e}")))?,
        seed: scn.seed,
        transport: transport.to_string(),
        mode: match mode {
            Mode::Lockstep => "lockstep".into(),
            Mode::Paced { speedup } => format!("paced x{speedup}"),
        },
    };
    LogWriter::create(path, &header).map_err(|e| CommandError::Usage(format!("cannot create {}: {e}", path.display())))
}

/// Write a finished run's trajectory.csv, pointing.svg, latency.{hgrm,svg}
/// and summary.json into `out` (`finepoint run` and `campaign --trial K`).
pub fn write_run_outputs(o: &RunOutcome, out: &OutputDir) -> Result<Vec<PathBuf>, CommandError> {
    let scn = &o.scenario;
    let rows = trajectory_rows(&o.records, &o.metrics);
    Ok(vec![
        out.write_csv("trajectory.csv", &rows)?,
        pointing_plot(&rows, &format!("{}: line-of-sight error, {} ticks", scn.name, rows.len()), out)?,
        o.latency.write_hgrm(out, scn.clock.duration_s)?,
        o.latency.write_svg(out, &format!("{}: latency ({}, {})", scn.name, o.summary.transport, o.summary.mode))?,
        out.write_json("summary.json", &o.summary)?,
    ])
}

/// Load, run, write trajectory.csv, pointing.svg, summary.json, latency.{hgrm,svg}, print.
pub fn run(r: &RunRequest) -> Result<(), CommandError> {
    let scn = load_scenario_with(&r.scenario, &r.overrides)?;
    let out = OutputDir::create(r.out.clone().unwrap_or_else(|| PathBuf::from("out").join(&scn.name)))?;
    let mut writer = match &r.record {
        Some(path) => Some(create_log(path, &scn, r.transport.name(), r.mode)?),
        None => None,
    };
    let mut on_tick = |t: &TickRecord| match writer.as_mut() {
        Some(w) => w.write_tick(t).map_err(|e| RunError::Record(e.to_string())),
        None => Ok(()),
    };
    let (o, failure) = execute_partial(&scn, &r.transport, r.mode, r.stop.as_deref(), &mut on_tick)?;
    let mut written = write_run_outputs(&o, &out)?;
    if let Some(w) = writer {
        let records = w.records();
        let path = w.finish().map_err(|e| CommandError::Usage(format!("cannot finish the record log: {e}")))?;
        eprintln!("recorded {records} records");
        written.push(path);
    }
    if r.json {
        let text = serde_json::to_string_pretty(&o.summary).map_err(|e| CommandError::Usage(format!("summary: {e}")))?;
        println!("{text}");
    } else {
        print_summary(&o.summary);
    }
    for p in written {
        eprintln!("wrote {}", p.display());
    }
    match failure {
        None => Ok(()),
        Some(e) => {
            eprintln!("run {} at tick {}: the files above hold the ticks before", o.summary.status, o.summary.tick_reached);
            Err(e.into())
        }
    }
}
