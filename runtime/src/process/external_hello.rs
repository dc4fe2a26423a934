//! The handshake of an external node, both sides: what each role must
//! read and write, the check of a received [`Hello`] against it (naming
//! the channel and every difference), and the node side's Hello and wait
//! for the scheduler's [`HelloReply`].

use crate::transport::ipc::{channel, IpcNode, IpcPublisher, WaitStrategy};
use crate::transport::{Publisher, Stamped, Subscriber, TransportError};
use finepoint_msgs::{
    command_mode, role, Command, Estimate, Hello, HelloReply, SensorSample, TypeOffer, CONTRACT_VERSION, HELLO_MAGIC,
};
use std::time::{Duration, Instant};

impl Stamped for Hello {
    fn stamp(&mut self, mono_ns: u64) {
        self.publish_mono_ns = mono_ns;
    }
    fn stamped_ns(&self) -> u64 {
        self.publish_mono_ns
    }
}

impl Stamped for HelloReply {
    fn stamp(&mut self, mono_ns: u64) {
        self.publish_mono_ns = mono_ns;
    }
    fn stamped_ns(&self) -> u64 {
        self.publish_mono_ns
    }
}

/// What a node of one role reads and writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RoleContract {
    /// "estimator" or "controller".
    pub role: &'static str,
    /// The [`Hello::role`] code.
    pub code: u32,
    /// The channel it reads.
    pub input_channel: &'static str,
    /// What it must read there.
    pub input: TypeOffer,
    /// The channel it writes.
    pub output_channel: &'static str,
    /// What it must write there.
    pub output: TypeOffer,
}

impl RoleContract {
    /// The contract of `role` ("estimator" or "controller"), None for any other name.
    pub fn of(role: &str) -> Option<Self> {
        match role {
            "estimator" => Some(Self {
                role: "estimator",
                code: role::ESTIMATOR,
                input_channel: channel::SENSORS,
                input: TypeOffer::of::<SensorSample>(),
                output_channel: channel::ESTIMATE,
                output: TypeOffer::of::<Estimate>(),
            }),
            "controller" => Some(Self {
                role: "controller",
                code: role::CONTROLLER,
                input_channel: channel::ESTIMATE,
                input: TypeOffer::of::<Estimate>(),
                output_channel: channel::COMMAND,
                output: TypeOffer::of::<Command>(),
            }),
            _ => None,
        }
    }

    /// The Hello a correct node of this role in process `pid` sends; a
    /// controller says what it commands (`mode`, [`command_mode`]).
    pub fn hello(&self, pid: u32, mode: u32) -> Hello {
        match self.code {
            role::ESTIMATOR => Hello::new::<SensorSample, Estimate>(self.code, pid, command_mode::NONE),
            _ => Hello::new::<Estimate, Command>(self.code, pid, mode),
        }
    }
}

/// Every difference between what a node offers on `channel` and what finepoint expects.
fn offer_differences(channel: &str, offered: &TypeOffer, expected: &TypeOffer) -> Option<String> {
    let mut what = Vec::new();
    if offered.type_name != expected.type_name {
        what.push(format!("type name {:?} (expected {:?})", offered.type_name, expected.type_name));
    }
    if offered.size != expected.size {
        what.push(format!("size {} bytes (expected {})", offered.size, expected.size));
    }
    if offered.alignment != expected.alignment {
        what.push(format!("alignment {} (expected {})", offered.alignment, expected.alignment));
    }
    if offered.layout_hash != expected.layout_hash {
        what.push(format!(
            "layout hash {:#018x} (expected {:#018x}: a field's name, offset, type or count differs)",
            offered.layout_hash, expected.layout_hash
        ));
    }
    (!what.is_empty()).then(|| format!("channel `{channel}`: offered {offered}, expected {expected}: {}", what.join("; ")))
}

/// Check a received Hello: the magic, the contract version, a known role,
/// the command mode (a controller's must be the run's `expected_mode`, the
/// estimator's 0) and both messages against the role's contract.
/// Ok(role name), or Err with (the role it claims, if any; what differs,
/// naming the channel).
pub fn check_hello(h: &Hello, expected_mode: u32) -> Result<&'static str, (Option<&'static str>, String)> {
    if h.magic != HELLO_MAGIC {
        return Err((None, format!("a Hello whose magic is {:#018x}, not {HELLO_MAGIC:#018x} (\"FPHELLO1\")", h.magic)));
    }
    let Some(name) = role::name(h.role) else {
        return Err((None, format!("a Hello with role {}: allowed are 1 (estimator) and 2 (controller)", h.role)));
    };
    if h.contract_version != CONTRACT_VERSION {
        return Err((
            Some(name),
            format!("wire-contract version {} offered, this finepoint speaks version {CONTRACT_VERSION}", h.contract_version),
        ));
    }
    let c = RoleContract::of(name).expect("a known role has a contract");
    let expected = if h.role == role::CONTROLLER { expected_mode } else { command_mode::NONE };
    let mode = (h.command_mode != expected).then(|| {
        let said = command_mode::name(h.command_mode).map_or(format!("{}", h.command_mode), |n| format!("{} ({n})", h.command_mode));
        let want = command_mode::name(expected).unwrap_or("none");
        match h.role {
            role::CONTROLLER => format!(
                "command_mode {said}, but this run's `--external-command` is {want} ({expected}): start the run with the mode the node commands, or make the node command {want}"
            ),
            _ => format!("command_mode {said}: an estimator's Hello says 0"),
        }
    });
    let diffs: Vec<String> = [
        mode,
        offer_differences(c.input_channel, &h.input(), &c.input),
        offer_differences(c.output_channel, &h.output(), &c.output),
    ]
    .into_iter()
    .flatten()
    .collect();
    if diffs.is_empty() {
        Ok(name)
    } else {
        Err((Some(name), diffs.join("\n  ")))
    }
}

/// Why a node's handshake did not end accepted.
#[derive(Debug, thiserror::Error)]
pub enum HandshakeError {
    /// The transport failed.
    #[error(transparent)]
    Transport(#[from] TransportError),
    /// The scheduler refused the Hello.
    #[error("the scheduler refused this node's hello: {0}")]
    Refused(String),
    /// No reply within the time allowed, or the scheduler is gone.
    #[error("no reply to this node's hello: {0}")]
    NoReply(String),
}

/// The node side: announce this process as `role` on the run's `hello`
/// channel (the scheduler must already be waiting; see docs/wire-contract.md),
/// commanding as `mode` says, and wait up to `timeout` for the scheduler's
/// answer (`gone` is asked every slice whether to give up: the scheduler
/// died). Returns the Hello's publisher — keep it until the run ends (a
/// sample lives in its publisher's memory) — and the accepted reply; a
/// refusal is an error carrying its reason.
pub fn send_hello(
    ipc: &IpcNode,
    role: &str,
    mode: u32,
    timeout: Duration,
    gone: &dyn Fn() -> bool,
) -> Result<(IpcPublisher<Hello>, HelloReply), HandshakeError> {
    let c = RoleContract::of(role).ok_or_else(|| TransportError::Ipc(format!("no such role `{role}`")))?;
    // The reply's subscriber first: the scheduler answers at once, with no history.
    let mut replies = ipc.subscriber::<HelloReply>(channel::HELLO_REPLY, WaitStrategy::Block)?;
    let mut publisher = ipc.publisher::<Hello>(channel::HELLO)?;
    let pid = std::process::id();
    publisher.publish(&c.hello(pid, mode))?;
    let start = Instant::now();
    while start.elapsed() < timeout {
        if gone() {
            return Err(HandshakeError::NoReply("the scheduler is gone".into()));
        }
        let Some(reply) = replies.receive(Duration::from_millis(100))? else { continue };
        if reply.pid != pid {
            continue; // the answer to the other external node
        }
        return match reply.accepted {
            1 => Ok((publisher, reply)),
            _ => Err(HandshakeError::Refused(reply.reason_text())),
        };
    }
    Err(HandshakeError::NoReply(format!("none within {} s", timeout.as_secs_f64())))
}
