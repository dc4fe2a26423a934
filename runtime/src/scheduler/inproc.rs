//! In-process nodes: the estimator and controller on their own threads,
//! connected by the in-process transport's channels (`transport::inproc`).

use super::{drive, DriveOptions, DriveOutcome, Mode, Ports, RunError, TickRecord};
use crate::nodes::{run_node, ControllerNode, EstimatorNode, NodeError, NodeWatch};
use crate::pace::Pace;
use crate::scenario::Scenario;
use crate::transport::inproc;
use finepoint_msgs::{Command, Estimate, SensorSample};
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// How long an in-process node waits for input before giving up (the
/// scheduler ends it sooner by dropping its channel).
const NODE_IDLE_LIMIT: Duration = Duration::from_secs(60);

/// The nodes' own failure: one that is not just a closed channel first.
fn node_failure(est: Result<u64, NodeError>, ctl: Result<u64, NodeError>) -> Option<NodeError> {
    let errors: Vec<NodeError> = [est.err(), ctl.err()].into_iter().flatten().collect();
    let mut transport_only = None;
    for e in errors {
        if !matches!(e, NodeError::Transport(_)) {
            return Some(e);
        }
        transport_only.get_or_insert(e);
    }
    transport_only
}

/// Start the nodes of `scn` on threads (the controller paced by `pace`),
/// hand the scheduler's ports to `f`, then stop the nodes; returns `f`'s
/// result and the nodes' own failure.
fn inproc_nodes<R>(
    scn: &Scenario,
    stop: Option<&AtomicBool>,
    pace: Option<Pace>,
    f: impl FnOnce(Ports<'_>) -> R,
) -> Result<(R, Option<NodeError>), RunError> {
    let mut est_node = EstimatorNode::from_scenario(scn).map_err(|e| RunError::Build(e.to_string()))?;
    let mut ctl_node = ControllerNode::from_scenario(scn).map_err(|e| RunError::Build(e.to_string()))?;
    if let Some(p) = pace {
        ctl_node = ctl_node.with_pace(p);
    }
    let (mut sensors_tx, mut sensors_rx) = inproc::channel::<SensorSample>("sensors");
    let (est_to_ctl, mut est_rx_ctl) = inproc::channel::<Estimate>("estimate");
    let (est_to_sched, mut est_rx_sched) = inproc::channel::<Estimate>("estimate");
    let (cmd_tx, mut cmd_rx) = inproc::channel::<Command>("command");
    let nan_at = scn.timing.controller_nan_at_tick;
    std::thread::scope(|s| {
        let est = s.spawn(move || {
            let mut pubs = [est_to_ctl, est_to_sched];
            run_node("estimator", &mut sensors_rx, &mut pubs, &NodeWatch::idle(NODE_IDLE_LIMIT), |m, out| {
                est_node.handle_into(m, out)
            })
        });
        let ctl = s.spawn(move || {
            let mut pubs = [cmd_tx];
            run_node("controller", &mut est_rx_ctl, &mut pubs, &NodeWatch::idle(NODE_IDLE_LIMIT), |m, out| {
                ctl_node.handle_into(m, out);
                crate::nodes::poison(out, nan_at);
                Ok::<_, std::convert::Infallible>(())
            })
        });
        let mut alive = || Ok(());
        let ports = Ports {
            sensors: &mut sensors_tx,
            estimates: &mut est_rx_sched,
            commands: &mut cmd_rx,
            liveness: &mut alive,
            stop,
            peer_timeout: scn.timing.peer_timeout(),
            allocation: None,
        };
        let result = f(ports);
        drop(sensors_tx);
        let joined = |h: std::thread::ScopedJoinHandle<'_, Result<u64, NodeError>>, node: &'static str| {
            h.join().unwrap_or_else(|_| Err(NodeError::Component { node, message: "the thread panicked".into() }))
        };
        let failure = node_failure(joined(est, "estimator"), joined(ctl, "controller"));
        Ok((result, failure))
    })
}

/// Start the nodes of `scn` on threads, hand the scheduler's ports to `f`,
/// then stop the nodes; a node's own failure wins over a scheduler timeout.
pub fn with_inproc_nodes<R>(
    scn: &Scenario,
    stop: Option<&AtomicBool>,
    f: impl FnOnce(Ports<'_>) -> Result<R, RunError>,
) -> Result<R, RunError> {
    match inproc_nodes(scn, stop, None, f)? {
        (_, Some(e)) if !matches!(e, NodeError::Transport(_)) => Err(e.into()),
        (Err(e), _) => Err(e),
        (Ok(_), Some(e)) => Err(e.into()),
        (Ok(r), None) => Ok(r),
    }
}

/// Run `scn` in-process; `on_tick` sees every finished tick.
pub fn run_inproc(
    scn: &Scenario,
    mode: Mode,
    stop: Option<&AtomicBool>,
    on_tick: &mut dyn FnMut(&TickRecord) -> Result<(), RunError>,
) -> Result<DriveOutcome, RunError> {
    let (mut outcome, node) = inproc_nodes(scn, stop, mode.pace(scn), |ports| drive(scn, DriveOptions { mode, on_tick }, ports))?;
    match node {
        Some(e) if !matches!(e, NodeError::Transport(_)) => outcome.failure = Some(e.into()),
        Some(e) if outcome.failure.is_none() => outcome.failure = Some(e.into()),
        _ => {}
    }
    Ok(outcome)
}
