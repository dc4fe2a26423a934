//! The log's header, channels and fixed payload sizes.

use bytemuck::{Pod, Zeroable};
use finepoint_msgs::{Command, Estimate, SensorSample};
use serde::{Deserialize, Serialize};

/// First bytes of every log.
pub const MAGIC: [u8; 8] = *b"FPLOG\0\r\n";
/// The format version this build writes and reads (6: the header names
/// the wire-contract version of the records, 4, whose type names end in
/// `::v4`; 5: a trailer ends a log that was finished). Older logs are refused.
pub const FORMAT_VERSION: u32 = 6;

/// The channel byte of the trailer's frame (never a record's channel).
pub const TRAILER_CHANNEL: u8 = 0xFF;

/// How the run that wrote a log ended, as its trailer says.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogEnd {
    /// The run completed every tick.
    Completed = 0,
    /// The run failed part-way (a node died or hung, a numeric fault).
    Failed = 1,
    /// SIGINT/SIGTERM stopped the run part-way.
    Interrupted = 2,
}

impl LogEnd {
    /// From the trailer's word.
    pub fn from_u32(v: u32) -> Option<Self> {
        [LogEnd::Completed, LogEnd::Failed, LogEnd::Interrupted].into_iter().find(|e| *e as u32 == v)
    }

    /// As summary.json's `status` spells it.
    pub fn name(self) -> &'static str {
        match self {
            LogEnd::Completed => "completed",
            LogEnd::Failed => "failed",
            LogEnd::Interrupted => "interrupted",
        }
    }
}

/// The payload of the trailer, the last frame of a finished log
/// (channel [`TRAILER_CHANNEL`], tick = the tick count): what a reader
/// checks the records against. A log without it was cut or its writer killed.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct Trailer {
    /// Ticks in the log.
    pub ticks: u64,
    /// Records before the trailer (4 per tick).
    pub records: u64,
    /// SHA-256 over every record's bytes (frame head, payload, checksum), in order.
    pub digest: [u8; 32],
    /// How the run ended ([`LogEnd`] as a number).
    pub end: u32,
    /// Zero.
    pub reserved: u32,
}

/// Bytes of a record's head: channel (1), tick (8, LE), payload length (4, LE).
pub const FRAME_HEAD_BYTES: usize = 13;

/// What the header records about the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogHeader {
    /// Version of finepoint that wrote the log.
    pub finepoint_version: String,
    /// Scenario name.
    pub scenario_name: String,
    /// The full scenario as resolved TOML.
    pub scenario_toml: String,
    /// The scenario seed (every random stream derives from it).
    pub seed: u64,
    /// "ipc" or "inproc" (the CLI names; "iceoryx2" in logs before 2026-12-16).
    pub transport: String,
    /// "lockstep" or "paced".
    pub mode: String,
    /// The wire-contract version of the recorded messages
    /// ([`finepoint_msgs::CONTRACT_VERSION`] when written).
    pub contract_version: u32,
}

impl LogHeader {
    /// What a reader refuses in a header whose checksum is intact (a
    /// crafted one): a transport or mode that no run writes, or a seed
    /// that is not the recorded scenario's.
    pub fn check(&self) -> Result<(), String> {
        // "iceoryx2": the ipc transport's name in logs before 2026-12-16.
        const TRANSPORTS: [&str; 4] = ["ipc", "inproc", "direct", "iceoryx2"];
        if !TRANSPORTS.contains(&self.transport.as_str()) {
            return Err(format!("transport {:?} is none of {TRANSPORTS:?}", self.transport));
        }
        let paced = self.mode.strip_prefix("paced x").and_then(|x| x.parse::<f64>().ok());
        if self.mode != "lockstep" && !paced.is_some_and(|x| x.is_finite() && x > 0.0) {
            return Err(format!("mode {:?} is neither \"lockstep\" nor \"paced xSPEEDUP\"", self.mode));
        }
        let scenario: toml::Table = toml::from_str(&self.scenario_toml).map_err(|e| format!("its scenario is not TOML: {e}"))?;
        match scenario.get("seed").and_then(toml::Value::as_integer) {
            Some(s) if s as u64 != self.seed => Err(format!("seed {} is not the recorded scenario's seed {s}", self.seed)),
            _ => Ok(()),
        }
    }
}

/// A record's channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// SensorSample.
    Sensors = 1,
    /// Estimate.
    Estimate = 2,
    /// Command (as used by the scheduler; a HELD stand-in after a miss).
    Command = 3,
    /// What the actuator applied.
    Applied = 4,
}

impl Channel {
    /// From the byte on disk.
    pub fn from_u8(v: u8) -> Option<Self> {
        [Channel::Sensors, Channel::Estimate, Channel::Command, Channel::Applied].into_iter().find(|c| *c as u8 == v)
    }

    /// Payload size of the channel, bytes.
    pub fn payload_len(self) -> usize {
        match self {
            Channel::Sensors => std::mem::size_of::<SensorSample>(),
            Channel::Estimate => std::mem::size_of::<Estimate>(),
            Channel::Command => std::mem::size_of::<Command>(),
            Channel::Applied => std::mem::size_of::<Applied>(),
        }
    }

    /// Name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Sensors => "sensors",
            Channel::Estimate => "estimate",
            Channel::Command => "command",
            Channel::Applied => "applied",
        }
    }
}

/// What the actuator did in a tick's interval and what was missing.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable)]
pub struct Applied {
    /// Torque produced from the switch instant to t_k+1, body frame, N·m:
    /// the ideal torquer's saturated command; with reaction wheels the
    /// mean, over the plant steps after the switch, of the body torque the
    /// actuators produced (the wheels' reaction to motor plus bearing
    /// friction torque, plus the magnetorquers' m × B). Replay does not
    /// need it: it re-runs the plant from the recorded command.
    pub torque_b_nm: [f64; 3],
    /// Bit 0: the command missed its deadline; bit 1: no estimate arrived in time.
    pub flags: u32,
    /// Plant steps after t_k before the command took effect (the applied
    /// instant: the configured delay, or the measured arrival in paced
    /// `at_arrival` mode) — what replay needs to reproduce the run.
    pub switch_steps: u32,
}

impl Applied {
    /// The command missed its deadline.
    pub const COMMAND_MISSED: u32 = 1;
    /// No estimate arrived in time.
    pub const ESTIMATE_MISSING: u32 = 2;
}
