//! The body of a node process (`finepoint node estimator|controller`): read
//! the scenario from stdin, open the run's iceoryx2 ports, say "ready",
//! then serve ticks until the stop tick.

use crate::nodes::{run_node, ControllerNode, EstimatorNode, NodeError};
use crate::scenario::{parse_scenario, ScenarioError};
use crate::transport::ipc::{IpcNode, WaitStrategy};
use crate::transport::TransportError;
use finepoint_msgs::{Command, Estimate, SensorSample};
use std::io::{Read, Write};
use std::path::Path;
use std::time::Duration;

/// Which node this process is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The MEKF.
    Estimator,
    /// The MPC / LQR.
    Controller,
}

/// Why a node process failed.
#[derive(Debug, thiserror::Error)]
pub enum ChildError {
    /// The scenario on stdin was unreadable.
    #[error("reading the scenario from stdin: {0}")]
    Stdin(std::io::Error),
    /// The scenario was invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// iceoryx2 failed.
    #[error(transparent)]
    Transport(#[from] TransportError),
    /// The node failed.
    #[error(transparent)]
    Node(#[from] NodeError),
    /// The node's component could not be built.
    #[error("{0}")]
    Build(String),
}

/// How long a node waits for input before deciding the scheduler is gone.
const IDLE_LIMIT: Duration = Duration::from_secs(60);

/// Serve as `role` under `prefix`.
pub fn run_child(role: Role, prefix: &str, wait: WaitStrategy, cpu: Option<usize>) -> Result<u64, ChildError> {
    if let Some(c) = cpu {
        super::pin_current_thread(c).map_err(ChildError::Build)?;
    }
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text).map_err(ChildError::Stdin)?;
    let scn = parse_scenario(&text, Path::new("<scenario from the scheduler>"))?;
    let ready = || {
        println!("ready");
        std::io::stdout().flush().ok();
    };
    match role {
        Role::Estimator => {
            let mut node = EstimatorNode::from_scenario(&scn).map_err(|e| ChildError::Build(e.to_string()))?;
            let ipc = IpcNode::new(prefix, "estimator")?;
            let mut sub = ipc.subscriber::<SensorSample>("sensors", wait)?;
            let mut pubs = [ipc.publisher::<Estimate>("estimate")?];
            ready();
            Ok(run_node("estimator", &mut sub, &mut pubs, IDLE_LIMIT, |m| node.handle(m))?)
        }
        Role::Controller => {
            let mut node = ControllerNode::from_scenario(&scn).map_err(|e| ChildError::Build(e.to_string()))?;
            let ipc = IpcNode::new(prefix, "controller")?;
            let mut sub = ipc.subscriber::<Estimate>("estimate", wait)?;
            let mut pubs = [ipc.publisher::<Command>("command")?];
            ready();
            let exit_at = scn.timing.controller_exit_at_tick;
            Ok(run_node("controller", &mut sub, &mut pubs, IDLE_LIMIT, |m| {
                if exit_at == Some(m.tick) {
                    // The [timing] crash knob: die without any goodbye, as a crash would.
                    std::process::exit(70);
                }
                Ok::<_, std::convert::Infallible>(node.handle(m))
            })?)
        }
    }
}
