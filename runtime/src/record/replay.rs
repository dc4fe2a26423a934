//! Replay: re-drive the estimator and controller from the recorded sensor
//! samples and compare what they produce with the recording, bit for bit;
//! with `full`, first re-run the plant and sensors from the recorded seeds
//! (fed the recorded commands) and compare the sensor samples.

use super::diff::{DiffSummary, Difference};
use super::format::Applied;
use super::reader::{Log, LoggedTick};
use super::rerun::PlantRerun;
use crate::nodes::Ticked;
use crate::scenario::{parse_scenario, Scenario};
use crate::scheduler::{receive_for, with_inproc_nodes, with_ipc_nodes, Ports, RunError, Transport};
use finepoint_msgs::SensorSample;
use std::path::Path;

/// What a replay found.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayReport {
    /// Ticks replayed.
    pub ticks: u64,
    /// Records compared.
    pub records: u64,
    /// The first difference, if any.
    pub difference: Option<Difference>,
    /// Every difference over the whole log, counted (the replay does not
    /// stop at the first: estimator and controller are fed the recorded
    /// inputs, so later ticks are still comparable).
    pub summary: DiffSummary,
    /// The first tick whose recorded command is a late-solve fallback
    /// (`status::LATE_FALLBACK`: a paced run's solve reached its wall-clock
    /// budget). Replay runs without a budget, so estimator and controller
    /// are compared only on the ticks before it.
    pub late_fallback_at: Option<u64>,
}

/// Why a replay could not run.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The scenario in the header is invalid for this build.
    #[error("the scenario in the log header: {0}")]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// The nodes failed.
    #[error(transparent)]
    Run(#[from] RunError),
}

fn replay_plant(scn: &Scenario, ticks: &[LoggedTick]) -> Result<DiffSummary, ReplayError> {
    let mut plant = PlantRerun::new(scn)?;
    let mut summary = DiffSummary::default();
    for t in ticks {
        summary.add(t.tick, "sensors", &t.sample, &plant.step(t).sample);
    }
    Ok(summary)
}

fn replay_nodes(ticks: &[LoggedTick], ports: Ports<'_>) -> Result<DiffSummary, RunError> {
    let (sensors, estimates, commands, mut watch) = ports.split();
    let mut summary = DiffSummary::default();
    for t in ticks {
        let k = t.tick;
        if let Err(e) = watch.check(k) {
            sensors.publish(&SensorSample::stop()).ok();
            return Err(e);
        }
        sensors.publish(&t.sample)?;
        let est = receive_for(estimates, "estimator", k, None, &mut watch, None)?;
        let cmd = receive_for(commands, "controller", k, None, &mut watch, None)?;
        let (Some(est), Some(cmd)) = (est, cmd) else {
            // Without a deadline a receive returns a message or an error.
            return Err(RunError::Silent { peer: "controller", seconds: watch.peer_timeout.as_secs_f64(), tick: k });
        };
        if t.applied.flags & Applied::ESTIMATE_MISSING == 0 {
            summary.add(k, "estimate", &t.estimate, &est);
        }
        if t.applied.flags & Applied::COMMAND_MISSED == 0 {
            summary.add(k, "command", &t.command, &cmd);
        }
    }
    sensors.publish(&SensorSample::stop())?;
    Ok(summary)
}

/// Replay `log` over `transport`.
pub fn replay(log: &Log, transport: &Transport, full: bool) -> Result<ReplayReport, ReplayError> {
    replay_with_stop(log, transport, full, None)
}

/// As [`replay`]; an in-process replay stops when `stop` is set (over
/// iceoryx2 the flag of the transport's options is used).
pub fn replay_with_stop(
    log: &Log,
    transport: &Transport,
    full: bool,
    stop: Option<&std::sync::atomic::AtomicBool>,
) -> Result<ReplayReport, ReplayError> {
    let mut scn = parse_scenario(&log.header.scenario_toml, Path::new("<log header>"))?;
    // A replay never depends on the wall clock: no solve budget (its nodes
    // are not paced, and the cap goes too).
    scn.controller.solve_time_limit_s = None;
    let ticks = log.ticks.len() as u64;
    let late = log.ticks.iter().position(|t| t.command.status == finepoint_msgs::status::LATE_FALLBACK);
    let late_fallback_at = late.map(|i| log.ticks[i].tick);
    let compared = &log.ticks[..late.unwrap_or(log.ticks.len())];
    let mut records = 0;
    if full {
        // The plant's samples differ: the nodes' comparison would only
        // repeat it (they are fed the recorded samples either way).
        let summary = replay_plant(&scn, &log.ticks)?;
        records += summary.compared;
        if !summary.identical() {
            return Ok(ReplayReport { ticks, records, difference: summary.first.clone(), summary, late_fallback_at });
        }
    }
    let summary = match transport {
        Transport::Inproc => with_inproc_nodes(&scn, stop, |ports| replay_nodes(compared, ports))?,
        Transport::Ipc(opts) => with_ipc_nodes(&scn, opts, |ports| replay_nodes(compared, ports))?.0,
    };
    Ok(ReplayReport { ticks, records: records + summary.compared, difference: summary.first.clone(), summary, late_fallback_at })
}
