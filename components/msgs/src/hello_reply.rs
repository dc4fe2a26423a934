//! The scheduler's answer to a [`crate::Hello`] (scheduler → external
//! node, channel `hello_reply`): accepted or refused with the reason, and
//! the run's start-up data — the flight model's values an outside law
//! needs (period, target, believed inertia, torque limit) and, with
//! reaction wheels, the flight model's wheel set (axes, rotor inertia,
//! limits, LSB, friction law) and magnetorquers. The same values are in
//! the node's environment (`FINEPOINT_*`, docs/wire-contract.md).

use crate::hello::{text_bytes, text_str};
use bytemuck::{Pod, Zeroable};
use iceoryx2::prelude::ZeroCopySend;

/// `HelloReply::magic`: the bytes "FPREPLY1" read as a little-endian u64.
pub const REPLY_MAGIC: u64 = u64::from_le_bytes(*b"FPREPLY1");

/// Bytes of [`HelloReply::reason`] (NUL-padded UTF-8).
pub const REASON_BYTES: usize = 512;

/// Most wheels a [`HelloReply`] describes (its arrays' length).
pub const MAX_WHEELS: usize = 4;

/// Values of [`HelloReply::actuator`].
pub mod actuator {
    /// The ideal body torquer.
    pub const IDEAL_TORQUER: u32 = 0;
    /// Reaction wheels (and magnetorquers, if `magnetorquer` = 1).
    pub const REACTION_WHEELS: u32 = 1;
}

/// The scheduler's answer to one Hello, sent once per Hello.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, Pod, Zeroable)]
#[type_name("finepoint::HelloReply::v4")]
pub struct HelloReply {
    /// [`REPLY_MAGIC`].
    pub magic: u64,
    /// The contract version the scheduler speaks ([`crate::CONTRACT_VERSION`]).
    pub contract_version: u32,
    /// 1 = accepted: open the data ports now; 0 = refused: `reason` says
    /// why, open nothing, drop the node and exit.
    pub accepted: u32,
    /// The pid of the Hello answered: a node reads only the reply with its own.
    pub pid: u32,
    /// The role of the Hello answered ([`crate::role`]; 0 if unknown).
    pub role: u32,
    /// The run's `--external-command` ([`crate::command_mode`]; 0 for the estimator).
    pub command_mode: u32,
    /// One of [`actuator`].
    pub actuator: u32,
    /// Reaction wheels (0 with the ideal torquer, else 3 or 4).
    pub wheel_count: u32,
    /// 1 = magnetorquers present (reaction wheels only).
    pub magnetorquer: u32,
    /// Control period T, s.
    pub period_s: f64,
    /// Target attitude q_rn, scalar first (Hamilton).
    pub target_q_rn: [f64; 4],
    /// Believed inertia, body frame, row-major, kg·m².
    pub inertia_b_kg_m2: [f64; 9],
    /// Per-axis body torque the controller may command and always get, N·m.
    pub torque_limit_nm: f64,
    /// Wheel spin axes, body frame, unit vectors, 3 numbers per wheel.
    pub wheel_axes_b: [f64; 3 * MAX_WHEELS],
    /// Rotor inertia about the spin axis, kg·m².
    pub wheel_inertia_kg_m2: f64,
    /// Motor torque limit per wheel, N·m.
    pub wheel_torque_limit_nm: f64,
    /// Speed limit relative to the body, rad/s.
    pub wheel_speed_limit_rad_s: f64,
    /// Torque-command quantum (LSB), N·m (0 = none).
    pub wheel_torque_lsb_nm: f64,
    /// Viscous friction coefficient c_v, N·m·s/rad.
    pub wheel_viscous_nm_s_rad: f64,
    /// Coulomb friction τ_c, N·m.
    pub wheel_coulomb_nm: f64,
    /// Speed Ω_s of the Coulomb smoothing τ_c·tanh(Ω/Ω_s), rad/s.
    pub wheel_coulomb_smoothing_rad_s: f64,
    /// Magnetorquer dipole limit per body axis, A·m² (0 without magnetorquers).
    pub dipole_limit_am2: [f64; 3],
    /// Why the Hello was refused, NUL-padded UTF-8 (empty when accepted).
    pub reason: [u8; REASON_BYTES],
    /// Monotonic clock at publish, ns (timing only).
    pub publish_mono_ns: u64,
}

impl HelloReply {
    /// A refusal of the Hello of `pid` (role code `role`) for `reason`
    /// (cut to [`REASON_BYTES`] at a character boundary).
    pub fn refused(pid: u32, role: u32, reason: &str) -> Self {
        Self {
            magic: REPLY_MAGIC,
            contract_version: crate::CONTRACT_VERSION,
            pid,
            role,
            reason: text_bytes(reason),
            ..Default::default()
        }
    }

    /// The reason, as text.
    pub fn reason_text(&self) -> String {
        text_str(&self.reason)
    }
}

impl Default for HelloReply {
    fn default() -> Self {
        Zeroable::zeroed()
    }
}
