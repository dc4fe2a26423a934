//! External nodes (`finepoint run … --external controller|estimator`): a
//! process the scheduler does not start takes a node's place. The scheduler
//! prints the prefix and the environment the process needs, waits (bounded)
//! for its [`Hello`] on the `hello` channel, refuses a mismatched layout by
//! name, waits until its ports are connected, and from then on watches it
//! like any node — by its reported pid, cross-checked against the live
//! iceoryx2 nodes under the run's prefix (it is not our child, so there is
//! no exit status to collect). See docs/wire-contract.md.

use super::external_env::{write_env_files, StartupData, ENV_PREFIX};
use super::external_hello::check_hello;
use crate::run_error::{NodeOutput, RunError};
use crate::transport::ipc::{channel, IpcNode, IpcPublisher, IpcSubscriber};
use crate::transport::{Publisher, Subscriber};
use finepoint_msgs::{command_mode, Command, Estimate, Hello, HelloReply, SensorSample};
use iceoryx2::node::NodeView;
use iceoryx2::prelude::*;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The default of `--external-timeout-s`.
pub const DEFAULT_CONNECT_TIMEOUT: Duration = Duration::from_secs(30);

/// Which nodes run outside the scheduler's control.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalOptions {
    /// Roles served by external processes ("estimator", "controller").
    pub roles: Vec<&'static str>,
    /// How long to wait for them to connect.
    pub timeout: Duration,
    /// The scenario file, for the printed command line.
    pub scenario: Option<PathBuf>,
    /// What an external controller commands (`--external-command`, one of
    /// [`command_mode`]; default body torque).
    pub command: u32,
    /// `--external-env FILE`: also write the environment there (JSON) and
    /// beside it with the extension `sh` (a shell file).
    pub env_file: Option<PathBuf>,
}

impl Default for ExternalOptions {
    fn default() -> Self {
        Self {
            roles: vec![],
            timeout: DEFAULT_CONNECT_TIMEOUT,
            scenario: None,
            command: command_mode::BODY_TORQUE,
            env_file: None,
        }
    }
}

impl ExternalOptions {
    /// Whether `role` is external.
    pub fn has(&self, role: &str) -> bool {
        self.roles.contains(&role)
    }
}

/// An external node that said hello.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExternalNode {
    /// Its role.
    pub role: &'static str,
    /// Its pid, as it reported it (and iceoryx2 confirmed).
    pub pid: u32,
}

/// Print, on stderr, what each external node needs to connect (and write
/// it to `--external-env FILE` when asked).
pub fn announce(prefix: &str, startup: &StartupData, opts: &ExternalOptions) -> Result<(), RunError> {
    let scenario = opts.scenario.as_ref().map(|p| p.display().to_string()).unwrap_or_else(|| "SCENARIO.toml".into());
    let envs: Vec<(&str, Vec<(String, String)>)> = opts.roles.iter().map(|r| (*r, startup.environment(prefix, r))).collect();
    // The files first: whoever reads the lines below finds them written.
    if let Some(file) = &opts.env_file {
        write_env_files(file, &envs)
            .map_err(|e| RunError::Build(format!("cannot write the external environment to {}: {e}", file.display())))?;
        eprintln!("external environment written to {} and {}", file.display(), file.with_extension("sh").display());
    }
    for (role, env) in &envs {
        let line = env.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(" ");
        eprintln!("external {role}: waiting up to {} s for it to connect under prefix {prefix}", opts.timeout.as_secs_f64());
        eprintln!("  environment: {line}");
        eprintln!("  e.g. the Python example: env {line} python3 examples/python/pd_controller.py");
        eprintln!("  or finepoint's own node: finepoint node {role} --external --prefix {prefix} < {scenario}");
    }
    // The machine-readable line (one per run), for scripts and tests.
    eprintln!("{ENV_PREFIX}={prefix}");
    Ok(())
}

/// Whether a live iceoryx2 node of process `pid` exists under `config`'s prefix.
fn iceoryx_node_alive(config: &Config, pid: u32) -> Option<bool> {
    let mut alive = false;
    Node::<ipc::Service>::list(config, |state| {
        if let NodeState::Alive(view) = state {
            if view.details().as_ref().is_some_and(|d| d.process_id().value() as u32 == pid) {
                alive = true;
                return CallbackProgression::Stop;
            }
        }
        CallbackProgression::Continue
    })
    .ok()?;
    Some(alive)
}

/// Whether the ports of an external `role` are connected: its subscriber
/// on its input channel and its publisher on its output channel.
fn connected(node: &IpcNode, role: &str) -> Result<bool, RunError> {
    Ok(match role {
        // The scheduler publishes the stop message on `estimate` as well.
        "estimator" => {
            node.connections::<SensorSample>(channel::SENSORS)?.1 >= 1 && node.connections::<Estimate>(channel::ESTIMATE)?.0 >= 2
        }
        // The scheduler subscribes to `estimate` as well.
        _ => node.connections::<Estimate>(channel::ESTIMATE)?.1 >= 2 && node.connections::<Command>(channel::COMMAND)?.0 >= 1,
    })
}

/// The scheduler's side of the handshake: the `hello` subscriber, the
/// `hello_reply` publisher and what an accepted reply carries.
pub struct Handshake<'a> {
    /// Receives the nodes' Hellos.
    pub hello: &'a mut IpcSubscriber<Hello>,
    /// Answers each Hello.
    pub reply: &'a mut IpcPublisher<HelloReply>,
    /// The start-up data of an accepted reply.
    pub startup: &'a StartupData,
}

/// How long a refused node is given to leave before its run's files go.
const REFUSED_GRACE: Duration = Duration::from_secs(1);

/// Whether `pid` is gone: no such process, a zombie, or its iceoryx2 node dead.
fn node_gone(config: &Config, pid: u32) -> bool {
    !super::pid_alive(pid) || zombie(pid) || iceoryx_node_alive(config, pid) == Some(false)
}

/// Wait until every external node of `opts` has said a valid hello and
/// connected its ports, within `opts.timeout`. Every Hello is answered: a
/// bad one is refused (the node is sent the reason and given
/// [`REFUSED_GRACE`] to leave before the run ends, naming the channel and
/// what differs); a good one is accepted with the start-up data. A node
/// that dies after its Hello is noticed within a receive slice (50 ms
/// here); a timeout names the node.
pub fn await_external(
    node: &IpcNode,
    hs: Handshake<'_>,
    opts: &ExternalOptions,
    stop: Option<&AtomicBool>,
) -> Result<Vec<ExternalNode>, RunError> {
    let start = Instant::now();
    let config = node.node().config().clone();
    let mut found: Vec<ExternalNode> = Vec::new();
    loop {
        if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            return Err(RunError::Interrupted { tick: 0 });
        }
        if let Some(h) = hs.hello.receive(Duration::from_millis(50))? {
            let checked = check_hello(&h, opts.command).and_then(|role| {
                if !opts.has(role) || found.iter().any(|n| n.role == role) {
                    let why = if opts.has(role) { "a second one" } else { "this run serves it itself (no --external)" };
                    return Err((Some(role), format!("role {role}: {why}")));
                }
                Ok(role)
            });
            match checked {
                Ok(role) => {
                    hs.reply.publish(&hs.startup.accepted(h.pid, h.role))?;
                    found.push(ExternalNode { role, pid: h.pid });
                }
                Err((role, message)) => {
                    let _ = hs.reply.publish(&HelloReply::refused(h.pid, h.role, &message));
                    let grace = Instant::now();
                    while !node_gone(&config, h.pid) && grace.elapsed() < REFUSED_GRACE {
                        std::thread::sleep(Duration::from_millis(10));
                    }
                    return Err(RunError::Spawn {
                        node: role.unwrap_or("external node"),
                        message: format!("external process {} refused (it was sent the reason):\n  {message}", h.pid),
                    });
                }
            }
        }
        if let Some(n) = found.iter().find(|n| node_gone(&config, n.pid)) {
            return Err(RunError::PeerDied {
                node: n.role,
                status: format!("external pid {}: gone after its hello, before its ports connected", n.pid),
                output: NodeOutput::Elsewhere,
            });
        }
        let mut ready = found.len() == opts.roles.len();
        for n in &found {
            ready = ready && connected(node, n.role)? && iceoryx_node_alive(&config, n.pid) == Some(true);
        }
        if ready {
            for n in &found {
                eprintln!("external {}: connected (pid {})", n.role, n.pid);
            }
            return Ok(found);
        }
        if start.elapsed() >= opts.timeout {
            let missing = opts.roles.iter().find(|r| !found.iter().any(|n| n.role == **r));
            let (role, what) = match missing {
                Some(r) => (*r, "said no hello"),
                None => (found[0].role, "was accepted but did not connect its ports"),
            };
            return Err(RunError::Spawn {
                node: role,
                message: format!(
                    "the external {role} {what} within {} s (`--external-timeout-s`); start it with the environment printed above",
                    opts.timeout.as_secs_f64()
                ),
            });
        }
    }
}

/// Watches the external nodes of a run.
pub struct ExternalWatch {
    config: Config,
    /// The nodes.
    pub nodes: Vec<ExternalNode>,
}

impl ExternalWatch {
    /// Watch `nodes` under `node`'s prefix.
    pub fn new(node: &IpcNode, nodes: Vec<ExternalNode>) -> Self {
        Self { config: node.node().config().clone(), nodes }
    }

    /// The pid of the external `role`, if it is one.
    pub fn pid(&self, role: &str) -> Option<u32> {
        self.nodes.iter().find(|n| n.role == role).map(|n| n.pid)
    }

    /// Err when an external node's process is gone or its iceoryx2 node is dead.
    pub fn check_alive(&self) -> Result<(), RunError> {
        for n in &self.nodes {
            let pid_ok = super::pid_alive(n.pid) && !zombie(n.pid);
            if !pid_ok || iceoryx_node_alive(&self.config, n.pid) == Some(false) {
                let status =
                    format!("external pid {}: {}", n.pid, if pid_ok { "its iceoryx2 node is dead" } else { "process gone" });
                return Err(RunError::PeerDied { node: n.role, status, output: NodeOutput::Elsewhere });
            }
        }
        Ok(())
    }

    /// After the stop message: wait up to `grace` for every external node
    /// to leave; say which did not (they are not ours to signal).
    pub fn wait_gone(&self, grace: Duration) {
        let start = Instant::now();
        let gone = |n: &ExternalNode| node_gone(&self.config, n.pid);
        while !self.nodes.iter().all(gone) && start.elapsed() < grace {
            std::thread::sleep(Duration::from_millis(10));
        }
        for n in self.nodes.iter().filter(|n| !gone(n)) {
            eprintln!("warning: the external {} (pid {}) is still running after the stop message", n.role, n.pid);
        }
    }
}

/// Whether `pid` is a zombie (exited, not yet reaped by its parent).
fn zombie(pid: u32) -> bool {
    let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else { return false };
    // The state follows the parenthesised command name, which may hold spaces.
    stat.rsplit_once(')').is_some_and(|(_, rest)| rest.trim_start().starts_with(['Z', 'X']))
}
