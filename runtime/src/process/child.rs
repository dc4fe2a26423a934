//! The body of a node process (`finepoint node estimator|controller`): read
//! the scenario from stdin, open the run's iceoryx2 ports, say "ready",
//! then serve ticks until the stop tick. The node also stops, within
//! [`crate::nodes::NODE_SLICE`], on SIGINT/SIGTERM (the scheduler's shutdown, or
//! `PR_SET_PDEATHSIG` when the scheduler dies) and when its parent pid
//! changes; returning drops its iceoryx2 node, which removes the files the
//! node created.

use crate::nodes::{poison, run_node, ControllerNode, EstimatorNode, NodeError, NodeWatch};
use crate::pace::Pace;
use crate::scenario::{parse_scenario, ScenarioError};
use crate::transport::ipc::{IpcNode, IpcPublisher, WaitStrategy};
use crate::transport::TransportError;
use finepoint_msgs::{command_mode, Command, Estimate, Hello, SensorSample};
use std::io::{Read, Write};
use std::path::Path;
use std::sync::atomic::AtomicBool;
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
    /// The signal handler could not be installed.
    #[error("cannot install the SIGTERM handler: {0}")]
    Signal(std::io::Error),
    /// An external node's handshake ended without acceptance.
    #[error(transparent)]
    Handshake(#[from] super::HandshakeError),
}

/// A flag set by SIGINT or SIGTERM.
fn stop_flag() -> Result<std::sync::Arc<AtomicBool>, ChildError> {
    let stop = std::sync::Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, std::sync::Arc::clone(&stop)).map_err(ChildError::Signal)?;
    }
    Ok(stop)
}

/// How long a node waits for input before deciding the scheduler is gone.
const IDLE_LIMIT: Duration = Duration::from_secs(60);

/// How a node process was started (`finepoint node …`'s options).
#[derive(Debug, Clone, Copy)]
pub struct ChildOptions {
    /// How the node waits for input.
    pub wait: WaitStrategy,
    /// The CPU to pin the process to.
    pub cpu: Option<usize>,
    /// The scheduler's pid: the node stops when it is no longer its parent.
    pub parent_pid: Option<u32>,
    /// Started by someone else for `run --external`: announce with a Hello
    /// instead of the "ready" line, and watch the scheduler's pid (from the
    /// prefix) instead of the parent.
    pub external: bool,
    /// Ask for the `--realtime` settings ([`super::realtime::apply`]) and
    /// report what was got on a `realtime {json}` line before "ready" (on
    /// stderr when external).
    pub realtime: bool,
    /// A paced run's speedup (`--paced-speedup`): the controller then gives
    /// each solve the time left to its command's deadline ([`Pace`]).
    pub paced_speedup: Option<f64>,
}

/// Serve as `role` under `prefix`, as `opts` say, until the stop tick.
pub fn run_child(role: Role, prefix: &str, opts: &ChildOptions) -> Result<u64, ChildError> {
    let ChildOptions { wait, cpu, parent_pid, external, realtime, paced_speedup } = *opts;
    let stop = stop_flag()?;
    let peer_pid = if external { super::parse_prefix(prefix).map(|(_, pid)| pid) } else { None };
    let watch = NodeWatch { idle_limit: IDLE_LIMIT, stop: Some(&stop), parent_pid, peer_pid };
    if watch.parent_gone() {
        return Err(NodeError::Stopped { node: "node", reason: "the scheduler process is gone" }.into());
    }
    if let Some(c) = cpu {
        super::pin_current_thread(c).map_err(ChildError::Build)?;
    }
    let rt = realtime.then(|| super::realtime::apply_at(true, super::realtime::NODE_FIFO_PRIORITY));
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text).map_err(ChildError::Stdin)?;
    let scn = parse_scenario(&text, Path::new("<scenario from the scheduler>"))?;
    // An external node says hello, and is answered, before it opens its
    // data ports; its Hello publisher is kept for the whole run. Its
    // controller commands wheel torques itself when the scenario flies wheels.
    let mode =
        if scn.flight_model().is_ok_and(|f| f.wheels.is_some()) { command_mode::WHEELS } else { command_mode::BODY_TORQUE };
    let hello = |ipc: &IpcNode, name: &str| -> Result<Option<IpcPublisher<Hello>>, ChildError> {
        if !external {
            return Ok(None);
        }
        if let Some(got) = &rt {
            eprintln!("{name}: --realtime: {}", got.text());
        }
        let (publisher, _reply) = super::send_hello(ipc, name, mode, IDLE_LIMIT, &|| watch.parent_gone())?;
        Ok(Some(publisher))
    };
    let ready = || {
        if external {
            return;
        }
        if let Some(got) = &rt {
            println!("{}", super::realtime::report_line(got));
        }
        println!("ready");
        std::io::stdout().flush().ok();
    };
    match role {
        Role::Estimator => {
            let mut node = EstimatorNode::from_scenario(&scn).map_err(|e| ChildError::Build(e.to_string()))?;
            let ipc = IpcNode::new(prefix, "estimator")?;
            let _hello = hello(&ipc, "estimator")?;
            let mut sub = ipc.subscriber::<SensorSample>("sensors", wait)?;
            let mut pubs = [ipc.publisher::<Estimate>("estimate")?];
            ready();
            Ok(run_node("estimator", &mut sub, &mut pubs, &watch, |m, out| node.handle_into(m, out))?)
        }
        Role::Controller => {
            let mut node = ControllerNode::from_scenario(&scn).map_err(|e| ChildError::Build(e.to_string()))?;
            if let Some(speedup) = paced_speedup {
                node = node.with_pace(Pace::new(&scn, speedup));
            }
            let ipc = IpcNode::new(prefix, "controller")?;
            let _hello = hello(&ipc, "controller")?;
            let mut sub = ipc.subscriber::<Estimate>("estimate", wait)?;
            let mut pubs = [ipc.publisher::<Command>("command")?];
            ready();
            let exit_at = scn.timing.controller_exit_at_tick;
            let nan_at = scn.timing.controller_nan_at_tick;
            Ok(run_node("controller", &mut sub, &mut pubs, &watch, |m, out| {
                if exit_at == Some(m.tick) {
                    // The [timing] crash knob: die without any goodbye, as a crash would.
                    std::process::exit(70);
                }
                node.handle_into(m, out);
                poison(out, nan_at);
                Ok::<_, std::convert::Infallible>(())
            })?)
        }
    }
}
