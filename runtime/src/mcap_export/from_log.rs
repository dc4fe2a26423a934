//! `finepoint log FILE.fplog --mcap OUT.mcap`: a recorded log as MCAP. The
//! wire channels are the log's records; the truth comes from re-running
//! the plant from the recorded seeds and commands, and is written only when
//! that re-run reproduces every recorded sensor sample bit for bit.

use super::writer::{McapExportError, McapRunInfo, McapWriter};
use crate::plant_sim::Interval;
use crate::record::{Applied, DiffSummary, Difference, Log, PlantRerun, RerunTick};
use crate::run_report::{Latency, RunStats};
use crate::scenario::{parse_scenario, ScenarioError};
use crate::scheduler::{RunError, TickRecord, TickTiming};
use std::path::{Path, PathBuf};

/// Why a log could not be exported.
#[derive(Debug, thiserror::Error)]
pub enum LogExportError {
    /// The scenario in the header is invalid for this build.
    #[error("the scenario in the log header: {0}")]
    Scenario(#[from] ScenarioError),
    /// Its plant cannot be built.
    #[error(transparent)]
    Plant(#[from] RunError),
    /// The MCAP file could not be written.
    #[error(transparent)]
    Mcap(#[from] McapExportError),
}

/// What an export wrote.
#[derive(Debug, Clone)]
pub struct LogExport {
    /// The MCAP file.
    pub path: PathBuf,
    /// Ticks exported.
    pub ticks: u64,
    /// Messages written (over every channel).
    pub messages: u64,
    /// Where this build's plant first departs from the recorded sensor
    /// samples; then the truth channels are not written (None: they are).
    pub truth_mismatch: Option<Difference>,
}

/// The tick record a logged tick stands for: its messages, the re-run
/// plant's truth, the recorded applied torque and switch step, and the
/// deadline flags (the scheduler's own stamps are not in a log: 0).
fn record_of(t: &crate::record::LoggedTick, re: &RerunTick) -> TickRecord {
    TickRecord {
        truth: re.truth,
        sample: t.sample,
        estimate: t.estimate,
        command: t.command,
        applied_b_nm: t.applied.torque_b_nm.into(),
        interval: Interval { switch_steps: t.applied.switch_steps, ..re.interval },
        timing: TickTiming {
            missed: t.applied.flags & Applied::COMMAND_MISSED != 0,
            estimate_missing: t.applied.flags & Applied::ESTIMATE_MISSING != 0,
            ..TickTiming::default()
        },
    }
}

/// Export `log` (read from `log_path`) to the MCAP file `out`.
pub fn export_log(log: &Log, log_path: impl AsRef<Path>, out: &Path) -> Result<LogExport, LogExportError> {
    let scn = parse_scenario(&log.header.scenario_toml, Path::new("<log header>"))?;
    let mut plant = PlantRerun::new(&scn)?;
    let reruns: Vec<RerunTick> = log.ticks.iter().map(|t| plant.step(t)).collect();
    let mut diff = DiffSummary::default();
    for (t, re) in log.ticks.iter().zip(&reruns) {
        diff.add(t.tick, "sensors", &t.sample, &re.sample);
    }
    let info = McapRunInfo::from_header(&log.header, format!("log {}", log_path.as_ref().display()), diff.identical());
    let mut w = McapWriter::create(out, &info)?;
    let mut stats = RunStats::new(&scn, 0.0, Latency::new(0, false));
    for (t, re) in log.ticks.iter().zip(&reruns) {
        let r = record_of(t, re);
        let m = stats.push(&r);
        w.write_tick(&r, &m)?;
    }
    let messages = w.messages();
    Ok(LogExport { path: w.finish()?, ticks: log.ticks.len() as u64, messages, truth_mismatch: diff.first })
}
