//! The lockstep scheduler: at tick k sample the plant, publish
//! `SensorSample{k}`, wait for `Command{k}` (and observe `Estimate{k}`),
//! then integrate [t_k, t_k+1) holding the command. Results do not depend
//! on wall-clock timing.

use crate::nodes::{run_node, ControllerNode, EstimatorNode, NodeError};
use crate::plant_sim::{PlantSim, Truth};
use crate::scenario::Scenario;
use crate::transport::{inproc, Publisher, Subscriber, TransportError};
use finepoint_msgs::{Command, Estimate, SensorSample};
use nalgebra::Vector3;
use std::time::Duration;

/// How long the scheduler waits for a peer before failing the run.
pub const PEER_TIMEOUT: Duration = Duration::from_secs(10);

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario could not be turned into a plant or node.
    #[error("cannot build the run: {0}")]
    Build(String),
    /// A transport failed.
    #[error(transparent)]
    Transport(#[from] TransportError),
    /// A node failed.
    #[error(transparent)]
    Node(#[from] NodeError),
    /// A peer said nothing in time.
    #[error("{peer} sent nothing for {seconds} s at tick {tick}: it is dead or stuck")]
    Silent {
        /// The silent peer.
        peer: &'static str,
        /// Seconds waited.
        seconds: u64,
        /// The tick waited on.
        tick: u64,
    },
    /// A message for the wrong tick arrived.
    #[error("{channel}: expected tick {expected}, got {got}")]
    OutOfStep {
        /// The channel.
        channel: &'static str,
        /// Expected tick.
        expected: u64,
        /// Received tick.
        got: u64,
    },
}

/// Everything that happened in one tick.
#[derive(Debug, Clone, Copy)]
pub struct TickRecord {
    /// The true state at t_k.
    pub truth: Truth,
    /// What the sensors published.
    pub sample: SensorSample,
    /// What the estimator published.
    pub estimate: Estimate,
    /// What the controller published.
    pub command: Command,
    /// The torque the actuator applied over [t_k, t_k+1).
    pub applied_b_nm: Vector3<f64>,
}

fn expect_tick(channel: &'static str, expected: u64, got: u64) -> Result<(), RunError> {
    if expected == got {
        Ok(())
    } else {
        Err(RunError::OutOfStep { channel, expected, got })
    }
}

/// Drive the plant in lockstep over any transport's scheduler-side ports.
pub fn drive_lockstep<PS, SE, SC>(
    scn: &Scenario,
    sensors: &mut PS,
    estimates: &mut SE,
    commands: &mut SC,
) -> Result<Vec<TickRecord>, RunError>
where
    PS: Publisher<SensorSample>,
    SE: Subscriber<Estimate>,
    SC: Subscriber<Command>,
{
    let mut plant = PlantSim::new(scn).map_err(|e| RunError::Build(e.to_string()))?;
    let mut records = Vec::with_capacity(scn.ticks() as usize);
    for k in 0..scn.ticks() {
        let (sample, truth) = plant.sample();
        sensors.publish(&sample)?;
        let silent = |peer| RunError::Silent { peer, seconds: PEER_TIMEOUT.as_secs(), tick: k };
        let command = commands.receive(PEER_TIMEOUT)?.ok_or_else(|| silent("controller"))?;
        expect_tick("command", k, command.tick)?;
        let estimate = estimates.receive(PEER_TIMEOUT)?.ok_or_else(|| silent("estimator"))?;
        expect_tick("estimate", k, estimate.tick)?;
        let applied_b_nm = plant.advance(&Vector3::from(command.torque_b_nm));
        records.push(TickRecord {
            truth,
            sample: {
                let mut s = sample;
                s.publish_mono_ns = 0;
                s
            },
            estimate,
            command,
            applied_b_nm,
        });
    }
    sensors.publish(&<SensorSample as crate::nodes::Ticked>::stop())?;
    Ok(records)
}

/// Run a scenario in lockstep with the estimator and controller on their
/// own threads, connected by in-process channels.
pub fn run_inproc(scn: &Scenario) -> Result<Vec<TickRecord>, RunError> {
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
        let result = drive_lockstep(scn, &mut sensors_tx, &mut est_rx_sched, &mut cmd_rx);
        drop(sensors_tx);
        let est_res = est.join().expect("estimator thread panicked");
        let ctl_res = ctl.join().expect("controller thread panicked");
        // A node's own failure explains a scheduler timeout better than the timeout does.
        match (result, est_res, ctl_res) {
            (Ok(r), Ok(_), Ok(_)) => Ok(r),
            (_, Err(e), _) | (_, _, Err(e)) if !matches!(e, NodeError::Transport(_)) => Err(e.into()),
            (Err(e), _, _) => Err(e),
            (Ok(_), Err(e), _) | (Ok(_), _, Err(e)) => Err(e.into()),
        }
    })
}
