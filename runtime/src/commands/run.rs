//! `finepoint run SCENARIO.toml`: a closed-loop run, its files and its summary.

use super::CommandError;
use crate::output::OutputDir;
use crate::run_report::{digest_records, pointing_plot, tick_metrics, trajectory_rows, RunSummary, TickMetrics};
use crate::scenario::{load_scenario, Scenario};
use crate::scheduler::{run_inproc, TickRecord};
use finepoint_controller::ControllerKind;
use std::path::PathBuf;

/// How the nodes are connected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Transport {
    /// Threads and crossbeam channels in one process.
    Inproc,
}

impl Transport {
    /// The name written to summary.json.
    pub fn name(&self) -> &'static str {
        match self {
            Transport::Inproc => "inproc",
        }
    }
}

/// What `finepoint run` was asked.
#[derive(Debug, Clone)]
pub struct RunRequest {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Transport.
    pub transport: Transport,
    /// Output directory (default out/<scenario name>).
    pub out: Option<PathBuf>,
    /// Print summary.json instead of the text summary.
    pub json: bool,
}

/// A finished run: its records, metrics and summary.
pub struct RunOutcome {
    /// The scenario that ran.
    pub scenario: Scenario,
    /// Per tick.
    pub records: Vec<TickRecord>,
    /// Per-tick metrics.
    pub metrics: Vec<TickMetrics>,
    /// The summary.
    pub summary: RunSummary,
}

/// Run a loaded scenario and summarise it (no files written).
pub fn execute(scn: &Scenario, transport: Transport) -> Result<RunOutcome, CommandError> {
    let records = match transport {
        Transport::Inproc => run_inproc(scn)?,
    };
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
    let summary =
        RunSummary::new(&scn.name, scn.seed, transport.name(), controller, &records, &metrics, digest_records(&records));
    Ok(RunOutcome { scenario: scn.clone(), records, metrics, summary })
}

/// Load, run, write trajectory.csv, pointing.svg and summary.json, print.
pub fn run(r: &RunRequest) -> Result<(), CommandError> {
    let scn = load_scenario(&r.scenario)?;
    let out = OutputDir::create(r.out.clone().unwrap_or_else(|| PathBuf::from("out").join(&scn.name)))?;
    let o = execute(&scn, r.transport)?;
    let rows = trajectory_rows(&o.records, &o.metrics);
    let written = vec![
        out.write_csv("trajectory.csv", &rows)?,
        pointing_plot(&rows, &format!("{}: line-of-sight error, {} ticks", scn.name, rows.len()), &out)?,
        out.write_json("summary.json", &o.summary)?,
    ];
    let s = &o.summary;
    if r.json {
        println!("{}", serde_json::to_string_pretty(s).expect("summary serialises"));
    } else {
        println!("{} — {} ticks, {} controller, {} transport, seed {}", s.scenario, s.ticks, s.controller, s.transport, s.seed);
        println!(
            "  RMS LOS error             {:.4}″ (whole run)   {:.4}″ (after 60 s)",
            s.rms_los_arcsec, s.rms_los_settled_arcsec
        );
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
        println!("  digest                    {}", s.digest);
    }
    for p in written {
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
