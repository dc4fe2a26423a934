//! In-process nodes: the estimator and controller on their own threads,
//! connected by crossbeam channels.

use super::{drive, DriveOptions, Mode, Ports, RunError, TickRecord, PEER_TIMEOUT};
use crate::nodes::{run_node, ControllerNode, EstimatorNode, NodeError};
use crate::scenario::Scenario;
use crate::transport::inproc;
use finepoint_msgs::{Command, Estimate, SensorSample};

/// Start the nodes of `scn` on threads, hand the scheduler's ports to `f`,
/// then stop the nodes; a node's own failure wins over a scheduler timeout.
pub fn with_inproc_nodes<R>(scn: &Scenario, f: impl FnOnce(Ports<'_>) -> Result<R, RunError>) -> Result<R, RunError> {
    let mut est_node = EstimatorNode::from_scenario(scn).map_err(|e| RunError::Build(e.to_string()))?;
    let mut ctl_node = ControllerNode::from_scenario(scn).map_err(|e| RunError::Build(e.to_string()))?;
    let (mut sensors_tx, mut sensors_rx) = inproc::channel::<SensorSample>("sensors");
    let (est_to_ctl, mut est_rx_ctl) = inproc::channel::<Estimate>("estimate");
    let (est_to_sched, mut est_rx_sched) = inproc::channel::<Estimate>("estimate");
    let (cmd_tx, mut cmd_rx) = inproc::channel::<Command>("command");
    std::thread::scope(|s| {
        let est = s.spawn(move || {
            let mut pubs = [est_to_ctl, est_to_sched];
            run_node("estimator", &mut sensors_rx, &mut pubs, PEER_TIMEOUT * 2, |m| est_node.handle(m))
        });
        let ctl = s.spawn(move || {
            let mut pubs = [cmd_tx];
            run_node("controller", &mut est_rx_ctl, &mut pubs, PEER_TIMEOUT * 2, |m| {
                Ok::<_, std::convert::Infallible>(ctl_node.handle(m))
            })
        });
        let mut alive = || Ok(());
        let ports = Ports {
            sensors: &mut sensors_tx,
            estimates: &mut est_rx_sched,
            commands: &mut cmd_rx,
            liveness: &mut alive,
            stop: None,
        };
        let result = f(ports);
        drop(sensors_tx);
        let est_res = est.join().expect("estimator thread panicked");
        let ctl_res = ctl.join().expect("controller thread panicked");
        match (result, est_res, ctl_res) {
            (Ok(r), Ok(_), Ok(_)) => Ok(r),
            (_, Err(e), _) | (_, _, Err(e)) if !matches!(e, NodeError::Transport(_)) => Err(e.into()),
            (Err(e), _, _) => Err(e),
            (Ok(_), Err(e), _) | (Ok(_), _, Err(e)) => Err(e.into()),
        }
    })
}

/// Run `scn` in-process; `on_tick` sees every finished tick.
pub fn run_inproc(
    scn: &Scenario,
    mode: Mode,
    on_tick: &mut dyn FnMut(&TickRecord) -> Result<(), RunError>,
) -> Result<Vec<TickRecord>, RunError> {
    with_inproc_nodes(scn, |ports| drive(scn, DriveOptions { mode, on_tick }, ports))
}
