//! The handshake message of an external node, both sides: what each role
//! must read and write, the check of a received [`Hello`] against it
//! (naming the channel and every difference), and the node side's send.

use crate::transport::ipc::{channel, IpcNode, IpcPublisher};
use crate::transport::{Publisher, Stamped, TransportError};
use finepoint_msgs::{role, Command, Estimate, Hello, SensorSample, TypeOffer, CONTRACT_VERSION, HELLO_MAGIC};

impl Stamped for Hello {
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

    /// The Hello a correct node of this role in process `pid` sends.
    pub fn hello(&self, pid: u32) -> Hello {
        match self.code {
            role::ESTIMATOR => Hello::new::<SensorSample, Estimate>(self.code, pid),
            _ => Hello::new::<Estimate, Command>(self.code, pid),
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
/// and both messages against the role's contract. Ok(role name), or Err
/// with (the role it claims, if any; what differs, naming the channel).
pub fn check_hello(h: &Hello) -> Result<&'static str, (Option<&'static str>, String)> {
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
    let diffs: Vec<String> =
        [offer_differences(c.input_channel, &h.input(), &c.input), offer_differences(c.output_channel, &h.output(), &c.output)]
            .into_iter()
            .flatten()
            .collect();
    if diffs.is_empty() {
        Ok(name)
    } else {
        Err((Some(name), diffs.join("\n  ")))
    }
}

/// The node side: announce this process as `role` on the run's `hello`
/// channel (the scheduler must already be waiting; see docs/wire-contract.md).
/// Keep the returned publisher until the run ends: a sample lives in its
/// publisher's memory, and dropping it early may take the Hello with it
/// before the scheduler has read it.
pub fn send_hello(ipc: &IpcNode, role: &str) -> Result<IpcPublisher<Hello>, TransportError> {
    let c = RoleContract::of(role).ok_or_else(|| TransportError::Ipc(format!("no such role `{role}`")))?;
    let mut publisher = ipc.publisher::<Hello>(channel::HELLO)?;
    publisher.publish(&c.hello(std::process::id()))?;
    Ok(publisher)
}
