//! A run over iceoryx2: the scheduler in this process, the estimator and the
//! controller as child processes, each run under its own prefix.

use super::{drive, BodyTorqueAllocation, DriveOptions, DriveOutcome, Mode, Ports, RunError, TickRecord};
use crate::nodes::Ticked;
use crate::process::{
    announce, await_external, unique_prefix, ChildNode, ChildSet, ExternalOptions, ExternalWatch, Handshake, PrefixGuard,
    StartupData, SHUTDOWN_GRACE,
};
use crate::scenario::Scenario;
use crate::transport::ipc::{channel, IpcNode, IpcPublisher, WaitStrategy};
use crate::transport::Publisher;
use finepoint_msgs::{command_mode, Command, Estimate, Hello, HelloReply, SensorSample};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// How an iceoryx2 run is set up.
#[derive(Debug, Clone)]
pub struct IpcOptions {
    /// The finepoint binary to start the nodes from.
    pub exe: PathBuf,
    /// How subscribers wait.
    pub wait: WaitStrategy,
    /// Set by SIGINT/SIGTERM.
    pub stop: Option<Arc<AtomicBool>>,
    /// The iceoryx2 prefix (default: a fresh unique one per run).
    pub prefix: Option<String>,
    /// CPUs for scheduler, estimator and controller (default: unpinned).
    pub pin: Option<[usize; 3]>,
    /// Nodes served by external processes instead of children (`--external`).
    pub external: ExternalOptions,
}

/// Process ids of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Pids {
    /// This process.
    pub scheduler: u32,
    /// The estimator process.
    pub estimator: u32,
    /// The controller process.
    pub controller: u32,
}

/// Run `scn` with the nodes in separate processes; `on_tick` sees every
/// finished tick. Returns what the drive produced and the pids (0 for a
/// node not started: a stop during start-up is an outcome interrupted at
/// tick 0; a node that cannot start is the error).
pub fn run_ipc(
    scn: &Scenario,
    mode: Mode,
    opts: &IpcOptions,
    on_tick: &mut dyn FnMut(&TickRecord) -> Result<(), RunError>,
) -> Result<(DriveOutcome, Pids), RunError> {
    let speedup = match mode {
        Mode::Paced { speedup } => Some(speedup),
        Mode::Lockstep => None,
    };
    let started = ipc_nodes(scn, opts, speedup, |ports| drive(scn, DriveOptions { mode, on_tick }, ports));
    let (mut outcome, pids, died) = match started {
        // Stopped while the nodes started: a run interrupted at tick 0, with
        // its outcome (and so its summary) like any interrupted run's.
        Err(e @ RunError::Interrupted { .. }) => {
            let pids = Pids { scheduler: std::process::id(), estimator: 0, controller: 0 };
            (DriveOutcome { ticks: 0, failure: Some(e) }, pids, None)
        }
        other => other?,
    };
    if let (Some(RunError::Transport(_)), Some(d)) = (&outcome.failure, died) {
        outcome.failure = Some(d);
    }
    Ok((outcome, pids))
}

/// Start the node processes of `scn`, hand the scheduler's ports to `f`,
/// then stop the children and remove every file of the run's prefix.
pub fn with_ipc_nodes<R>(
    scn: &Scenario,
    opts: &IpcOptions,
    f: impl FnOnce(Ports<'_>) -> Result<R, RunError>,
) -> Result<(R, Pids), RunError> {
    let (result, pids, died) = ipc_nodes(scn, opts, None, f)?;
    match (result, died) {
        (Ok(r), _) => Ok((r, pids)),
        // A closed channel is the symptom; the dead child is the cause.
        (Err(RunError::Transport(_)), Some(d)) => Err(d),
        (Err(e), _) => Err(e),
    }
}

/// Remove the leftovers of dead runs, saying what went.
fn sweep() {
    let stale = crate::process::sweep_stale();
    if !stale.is_empty() {
        let files: usize = stale.iter().map(|s| s.files.len()).sum();
        eprintln!("removed {files} stale iceoryx2 files of {} dead finepoint runs (see `finepoint clean`)", stale.len());
    }
}

/// The body of [`with_ipc_nodes`]: also returns a child's death, if one
/// died. With `paced_speedup` the controller is told the run's pace.
fn ipc_nodes<R>(
    scn: &Scenario,
    opts: &IpcOptions,
    paced_speedup: Option<f64>,
    f: impl FnOnce(Ports<'_>) -> R,
) -> Result<(R, Pids, Option<RunError>), RunError> {
    sweep();
    let guard = PrefixGuard::new(opts.prefix.clone().unwrap_or_else(unique_prefix));
    let prefix = guard.prefix().to_string();
    let toml = toml::to_string(scn).map_err(|e| RunError::Build(format!("cannot serialise the scenario: {e}")))?;
    let extra: Vec<String> = match opts.wait {
        WaitStrategy::Block => vec![],
        WaitStrategy::SpinThenBlock(d) => vec!["--spin-us".into(), d.as_micros().to_string()],
    };
    if let Some([s, _, _]) = opts.pin {
        crate::process::pin_current_thread(s).map_err(RunError::Build)?;
    }
    let stop = opts.stop.as_deref();
    // An external controller's body torque, allocated here to the wheels.
    let allocation = match opts.external.has("controller") && opts.external.command == command_mode::BODY_TORQUE {
        true => BodyTorqueAllocation::new(scn)?,
        false => None,
    };
    let result = {
        let node = IpcNode::new(&prefix, "scheduler")?;
        let mut sensors = node.publisher::<SensorSample>("sensors")?;
        // The stop message goes to the controller's input too, not only
        // through the estimator, which may be the node that is gone.
        let mut estimate_stop = node.publisher::<Estimate>("estimate")?;
        let mut estimates = node.subscriber::<Estimate>("estimate", opts.wait)?;
        let mut commands = node.subscriber::<Command>("command", opts.wait)?;
        let mut hello = match opts.external.roles.is_empty() {
            true => None,
            false => Some((
                node.subscriber::<Hello>(channel::HELLO, WaitStrategy::Block)?,
                node.publisher::<HelloReply>(channel::HELLO_REPLY)?,
                StartupData::new(scn, opts.external.command)?,
            )),
        };
        let mut children = ChildSet::default();
        for (i, name) in ["estimator", "controller"].into_iter().enumerate().filter(|(_, n)| !opts.external.has(n)) {
            let mut args = extra.clone();
            if let Some(pin) = opts.pin {
                args.extend(["--cpu".to_string(), pin[i + 1].to_string()]);
            }
            if let Some(speedup) = paced_speedup.filter(|_| name == "controller") {
                // `{:?}` prints an f64 that parses back to the same value.
                args.extend(["--paced-speedup".to_string(), format!("{speedup:?}")]);
            }
            match ChildNode::spawn(&opts.exe, name, &prefix, &args, &toml, stop) {
                Ok(c) => children.nodes.push(c),
                Err(e) => {
                    stop_children(&mut sensors, &mut estimate_stop, &mut children);
                    return Err(e);
                }
            }
        }
        if let Some((_, _, startup)) = &hello {
            if let Err(e) = announce(&prefix, startup, &opts.external) {
                stop_children(&mut sensors, &mut estimate_stop, &mut children);
                return Err(e);
            }
        }
        let handshake = hello.as_mut().map(|(hello, reply, startup)| Handshake { hello, reply, startup });
        let external = match handshake.map(|hs| await_external(&node, hs, &opts.external, stop)) {
            None => ExternalWatch::new(&node, vec![]),
            Some(Ok(nodes)) => ExternalWatch::new(&node, nodes),
            Some(Err(e)) => {
                // The children started already wait for ticks: stop them as a run's end would.
                stop_children(&mut sensors, &mut estimate_stop, &mut children);
                return Err(e);
            }
        };
        let pid = |name| children.pid(name).or(external.pid(name)).unwrap_or(0);
        let pids = Pids { scheduler: std::process::id(), estimator: pid("estimator"), controller: pid("controller") };
        let mut alive = || children.check_alive().and_then(|_| external.check_alive());
        let ports = Ports {
            sensors: &mut sensors,
            estimates: &mut estimates,
            commands: &mut commands,
            liveness: &mut alive,
            stop,
            peer_timeout: scn.timing.peer_timeout(),
            allocation: allocation.as_ref(),
        };
        let result = f(ports);
        let died = children.check_alive().and_then(|_| external.check_alive()).err();
        stop_children(&mut sensors, &mut estimate_stop, &mut children);
        external.wait_gone(2 * SHUTDOWN_GRACE);
        (result, pids, died)
    };
    drop(guard);
    Ok(result)
}

/// Send the stop message on both nodes' inputs — the estimator's and the
/// controller's — so that every surviving node ends on it at once, even
/// when the node that would forward it is gone; then stop the children
/// ([`ChildSet::shutdown`]) and, when one did not end on the stop, say how
/// each ended.
fn stop_children(sensors: &mut IpcPublisher<SensorSample>, estimate_stop: &mut IpcPublisher<Estimate>, children: &mut ChildSet) {
    // An error here only means no one listens on that input any more.
    let _ = sensors.publish(&SensorSample::stop());
    let _ = estimate_stop.publish(&Estimate::stop());
    children.shutdown(SHUTDOWN_GRACE);
    if let Some(line) = children.ends_line() {
        eprintln!("{line}");
    }
}
