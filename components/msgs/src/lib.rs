//! finepoint-msgs: the wire contract between the scheduler, the estimator
//! and the controller — `#[repr(C)]`, `Copy`, fixed-size messages that
//! iceoryx2 can move through shared memory without serialisation. They are
//! also `bytemuck::Pod` (no padding, every bit pattern valid), which is how
//! the record log stores them byte for byte.
//!
//! Every message carries its `tick` and simulation time `t_ns`, and
//! wall-clock monotonic stamps taken at publish. The stamps are timing,
//! never behaviour: [`Deterministic::write_deterministic`] writes every field
//! *except* them, and that is what determinism digests and replay compare.
//!
//! ```
//! use finepoint_msgs::{Command, Deterministic};
//! let mut a = Command::default();
//! a.tick = 7;
//! a.torque_b_nm = [1e-6, 0.0, -2e-6];
//! let mut b = a;
//! b.publish_mono_ns = 123_456; // timing differs ...
//! b.solve_ns = 999;
//! let (mut ba, mut bb) = (Vec::new(), Vec::new());
//! a.write_deterministic(&mut ba);
//! b.write_deterministic(&mut bb);
//! assert_eq!(ba, bb); // ... behaviour does not.
//! ```

#![warn(missing_docs)]

use bytemuck::{Pod, Zeroable};
use iceoryx2::prelude::ZeroCopySend;

mod hello;
pub mod layout;
mod wire;

pub use hello::{role, Hello, TypeOffer, CONTRACT_VERSION, HELLO_MAGIC, TYPE_NAME_BYTES};
pub use layout::{layout_hash, WireField, WireLayout, WireScalar, WireType};

/// Number of error states of the estimator (δθ, δω, δb, δτ, δτ̇).
pub const ERROR_STATES: usize = 15;

/// The type of a deterministic field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldKind {
    /// Unsigned 64-bit integer.
    U64,
    /// Unsigned 32-bit integer.
    U32,
    /// 64-bit float.
    F64,
}

impl FieldKind {
    /// Bytes per element.
    pub fn size(self) -> usize {
        match self {
            FieldKind::U64 | FieldKind::F64 => 8,
            FieldKind::U32 => 4,
        }
    }
}

/// One field of a message's deterministic encoding: name, kind, element count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldSpec {
    /// Field name as in the struct.
    pub name: &'static str,
    /// Element type.
    pub kind: FieldKind,
    /// Number of elements (1 for scalars).
    pub count: usize,
}

const fn field(name: &'static str, kind: FieldKind, count: usize) -> FieldSpec {
    FieldSpec { name, kind, count }
}

/// Writes the behaviour-defining fields of a message (no timing stamps) as
/// little-endian bytes, in the order and layout [`Deterministic::FIELDS`] lists.
pub trait Deterministic {
    /// The deterministic fields, in encoding order.
    const FIELDS: &'static [FieldSpec];
    /// Append the deterministic bytes to `out`.
    fn write_deterministic(&self, out: &mut Vec<u8>);
}

fn put_f64s(out: &mut Vec<u8>, v: &[f64]) {
    for x in v {
        out.extend_from_slice(&x.to_le_bytes());
    }
}

/// Sensor samples taken from the plant state at t_k (scheduler → estimator).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, Pod, Zeroable)]
#[type_name("finepoint::SensorSample::v3")]
pub struct SensorSample {
    /// Control tick k.
    pub tick: u64,
    /// Simulation time t_k, ns.
    pub t_ns: u64,
    /// Gyro rate measurement, body frame, rad/s.
    pub gyro_rad_s: [f64; 3],
    /// Star tracker attitude measurement q̃_bn, scalar-first.
    pub star_tracker_q_bn: [f64; 4],
    /// Telescope line-of-sight angles of the guide star, rad.
    pub telescope_los_rad: [f64; 2],
    /// 1 when the guide star was inside the telescope's field, else 0.
    pub telescope_valid: u32,
    /// 1 when the star tracker produced a solution, else 0.
    pub star_tracker_valid: u32,
    /// The actuator's report: the command it was executing at t_k−1 (held
    /// from the interval before), body frame, N·m — the command as received,
    /// not the torque the actuator produced (flight software never sees
    /// the plant's saturation).
    pub command_previous_b_nm: [f64; 3],
    /// The actuator's report: the command it switched to during
    /// [t_k−1, t_k), N·m (equal to the previous one after a missed command).
    pub command_current_b_nm: [f64; 3],
    /// When the actuator switched to `command_current_b_nm`, ns after t_k−1
    /// (the computational delay; 0 = at t_k−1, the period = not at all).
    pub command_switch_ns: u64,
    /// Reaction-wheel tachometers at t_k: each wheel's speed relative to
    /// the body about its spin axis, rad/s, in the order of the scenario's
    /// wheel set (0 for wheels the set does not have; all 0 with the ideal
    /// torquer).
    pub wheel_speed_rad_s: [f64; 4],
    /// Magnetometer: the geomagnetic field at t_k in the body frame, T
    /// (0 when `magnetometer_valid` is 0).
    pub magnetometer_b_t: [f64; 3],
    /// Number of reaction wheels (0 = the ideal body torquer, else 3 or 4).
    pub wheel_count: u32,
    /// 1 when the magnetometer produced a sample (only with magnetorquers), else 0.
    pub magnetometer_valid: u32,
    /// Monotonic clock at publish, ns (timing only).
    pub publish_mono_ns: u64,
}

impl Default for SensorSample {
    fn default() -> Self {
        Self {
            tick: 0,
            t_ns: 0,
            gyro_rad_s: [0.0; 3],
            star_tracker_q_bn: [1.0, 0.0, 0.0, 0.0],
            telescope_los_rad: [0.0; 2],
            telescope_valid: 0,
            star_tracker_valid: 0,
            command_previous_b_nm: [0.0; 3],
            command_current_b_nm: [0.0; 3],
            command_switch_ns: 0,
            wheel_speed_rad_s: [0.0; 4],
            magnetometer_b_t: [0.0; 3],
            wheel_count: 0,
            magnetometer_valid: 0,
            publish_mono_ns: 0,
        }
    }
}

impl Deterministic for SensorSample {
    const FIELDS: &'static [FieldSpec] = &[
        field("tick", FieldKind::U64, 1),
        field("t_ns", FieldKind::U64, 1),
        field("gyro_rad_s", FieldKind::F64, 3),
        field("star_tracker_q_bn", FieldKind::F64, 4),
        field("telescope_los_rad", FieldKind::F64, 2),
        field("telescope_valid", FieldKind::U32, 1),
        field("star_tracker_valid", FieldKind::U32, 1),
        field("command_previous_b_nm", FieldKind::F64, 3),
        field("command_current_b_nm", FieldKind::F64, 3),
        field("command_switch_ns", FieldKind::U64, 1),
        field("wheel_speed_rad_s", FieldKind::F64, 4),
        field("magnetometer_b_t", FieldKind::F64, 3),
        field("wheel_count", FieldKind::U32, 1),
        field("magnetometer_valid", FieldKind::U32, 1),
    ];
    fn write_deterministic(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.tick.to_le_bytes());
        out.extend_from_slice(&self.t_ns.to_le_bytes());
        put_f64s(out, &self.gyro_rad_s);
        put_f64s(out, &self.star_tracker_q_bn);
        put_f64s(out, &self.telescope_los_rad);
        out.extend_from_slice(&self.telescope_valid.to_le_bytes());
        out.extend_from_slice(&self.star_tracker_valid.to_le_bytes());
        put_f64s(out, &self.command_previous_b_nm);
        put_f64s(out, &self.command_current_b_nm);
        out.extend_from_slice(&self.command_switch_ns.to_le_bytes());
        put_f64s(out, &self.wheel_speed_rad_s);
        put_f64s(out, &self.magnetometer_b_t);
        out.extend_from_slice(&self.wheel_count.to_le_bytes());
        out.extend_from_slice(&self.magnetometer_valid.to_le_bytes());
    }
}

/// The estimator's state estimate at t_k (estimator → controller, scheduler).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, Pod, Zeroable)]
#[type_name("finepoint::Estimate::v4")]
pub struct Estimate {
    /// Control tick k.
    pub tick: u64,
    /// Simulation time t_k, ns.
    pub t_ns: u64,
    /// 1 once the filter is initialised (its estimate is usable), else 0.
    pub valid: u32,
    /// What the χ² innovation gate did this tick ([`rejected`]): bit 0 the
    /// telescope was rejected, bit 1 the star tracker; bits 2 and 3: the
    /// telescope / star tracker failed the gate but was fused by the
    /// lock-out recovery.
    pub rejected: u32,
    /// Estimated attitude q̂_bn, scalar-first.
    pub q_bn: [f64; 4],
    /// Estimated body rate, rad/s.
    pub omega_b_rad_s: [f64; 3],
    /// Estimated gyro bias, rad/s.
    pub gyro_bias_rad_s: [f64; 3],
    /// Estimated external torque, body frame, N·m.
    pub torque_b_nm: [f64; 3],
    /// Estimated rate of change of the external torque, N·m/s.
    pub torque_rate_b_nm_s: [f64; 3],
    /// The command the actuator reported holding at t_k (its report in the
    /// SensorSample: the last command it switched to), N·m — what acts until
    /// the next command takes effect, for the controller's delay prediction.
    pub actuator_command_b_nm: [f64; 3],
    /// Reaction-wheel speeds relative to the body at t_k, rad/s (the
    /// SensorSample's tachometers, passed on for the wheel allocation and
    /// momentum management; 0 with the ideal torquer).
    pub wheel_speed_rad_s: [f64; 4],
    /// Geomagnetic field at t_k, body frame, T (the magnetometer sample
    /// passed on for the desaturation law; 0 when `magnetic_field_valid` is 0).
    pub magnetic_field_b_t: [f64; 3],
    /// Number of reaction wheels (the SensorSample's `wheel_count`).
    pub wheel_count: u32,
    /// 1 when `magnetic_field_b_t` holds a magnetometer sample, else 0.
    pub magnetic_field_valid: u32,
    /// The estimated torque effectiveness E, row-major 3 × 3: the body
    /// responds to a commanded torque u as the flight model's inertia would
    /// to E·u (the identity when the filter believes its inertia exact). A
    /// controller that wants the flight model's response to u_des commands
    /// E⁻¹·u_des.
    pub torque_effectiveness: [f64; 9],
    /// The estimated star-tracker alignment relative to the telescope (the
    /// tracker measures q_bn ⊗ M), rotation vector, rad (0: as believed).
    pub star_tracker_alignment_rad: [f64; 3],
    /// Its 1σ per axis, rad.
    pub star_tracker_alignment_sigma_rad: [f64; 3],
    /// Error-state covariance, row-major 15 × 15, over [δθ, δω, δb, δτ, δτ̇].
    pub covariance: [f64; ERROR_STATES * ERROR_STATES],
    /// Estimator compute time for this tick, ns (timing only).
    pub compute_ns: u64,
    /// Monotonic clock when the SensorSample was received, ns (timing only).
    pub received_mono_ns: u64,
    /// Monotonic clock at publish, ns (timing only).
    pub publish_mono_ns: u64,
}

impl Default for Estimate {
    fn default() -> Self {
        Self {
            tick: 0,
            t_ns: 0,
            valid: 0,
            rejected: 0,
            q_bn: [1.0, 0.0, 0.0, 0.0],
            omega_b_rad_s: [0.0; 3],
            gyro_bias_rad_s: [0.0; 3],
            torque_b_nm: [0.0; 3],
            torque_rate_b_nm_s: [0.0; 3],
            actuator_command_b_nm: [0.0; 3],
            wheel_speed_rad_s: [0.0; 4],
            magnetic_field_b_t: [0.0; 3],
            wheel_count: 0,
            magnetic_field_valid: 0,
            torque_effectiveness: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            star_tracker_alignment_rad: [0.0; 3],
            star_tracker_alignment_sigma_rad: [0.0; 3],
            covariance: [0.0; ERROR_STATES * ERROR_STATES],
            compute_ns: 0,
            received_mono_ns: 0,
            publish_mono_ns: 0,
        }
    }
}

impl Deterministic for Estimate {
    const FIELDS: &'static [FieldSpec] = &[
        field("tick", FieldKind::U64, 1),
        field("t_ns", FieldKind::U64, 1),
        field("valid", FieldKind::U32, 1),
        field("rejected", FieldKind::U32, 1),
        field("q_bn", FieldKind::F64, 4),
        field("omega_b_rad_s", FieldKind::F64, 3),
        field("gyro_bias_rad_s", FieldKind::F64, 3),
        field("torque_b_nm", FieldKind::F64, 3),
        field("torque_rate_b_nm_s", FieldKind::F64, 3),
        field("actuator_command_b_nm", FieldKind::F64, 3),
        field("wheel_speed_rad_s", FieldKind::F64, 4),
        field("magnetic_field_b_t", FieldKind::F64, 3),
        field("wheel_count", FieldKind::U32, 1),
        field("magnetic_field_valid", FieldKind::U32, 1),
        field("torque_effectiveness", FieldKind::F64, 9),
        field("star_tracker_alignment_rad", FieldKind::F64, 3),
        field("star_tracker_alignment_sigma_rad", FieldKind::F64, 3),
        field("covariance", FieldKind::F64, ERROR_STATES * ERROR_STATES),
    ];
    fn write_deterministic(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.tick.to_le_bytes());
        out.extend_from_slice(&self.t_ns.to_le_bytes());
        out.extend_from_slice(&self.valid.to_le_bytes());
        out.extend_from_slice(&self.rejected.to_le_bytes());
        put_f64s(out, &self.q_bn);
        put_f64s(out, &self.omega_b_rad_s);
        put_f64s(out, &self.gyro_bias_rad_s);
        put_f64s(out, &self.torque_b_nm);
        put_f64s(out, &self.torque_rate_b_nm_s);
        put_f64s(out, &self.actuator_command_b_nm);
        put_f64s(out, &self.wheel_speed_rad_s);
        put_f64s(out, &self.magnetic_field_b_t);
        out.extend_from_slice(&self.wheel_count.to_le_bytes());
        out.extend_from_slice(&self.magnetic_field_valid.to_le_bytes());
        put_f64s(out, &self.torque_effectiveness);
        put_f64s(out, &self.star_tracker_alignment_rad);
        put_f64s(out, &self.star_tracker_alignment_sigma_rad);
        put_f64s(out, &self.covariance);
    }
}

/// Bits of [`Estimate::rejected`].
pub mod rejected {
    /// The telescope sample failed the innovation gate.
    pub const TELESCOPE: u32 = 1;
    /// The star-tracker sample failed the innovation gate.
    pub const STAR_TRACKER: u32 = 2;
    /// The telescope sample failed the gate but was fused by the lock-out recovery.
    pub const TELESCOPE_RECOVERED: u32 = 4;
    /// The star-tracker sample failed the gate but was fused by the lock-out recovery.
    pub const STAR_TRACKER_RECOVERED: u32 = 8;
}

/// Solver status codes carried in [`Command::status`].
pub mod status {
    /// The QP was solved to full accuracy.
    pub const SOLVED: u32 = 0;
    /// The QP was solved to reduced accuracy (used, counted).
    pub const ALMOST_SOLVED: u32 = 1;
    /// The solver failed; the LQR fallback was applied.
    pub const FAILED: u32 = 2;
    /// The command came from the LQR law by design (no QP).
    pub const LQR: u32 = 3;
    /// No command arrived by the deadline: the scheduler held the last one.
    pub const HELD: u32 = 4;
    /// The estimate was not valid (filter not initialised): zero torque, no law ran.
    pub const NO_ESTIMATE: u32 = 5;
    /// The QP's solve reached its budget (paced mode: the time to the
    /// command's deadline less the publish margin, measured from the
    /// solve's start); the LQR fallback was applied (`fallback` = 1).
    pub const LATE_FALLBACK: u32 = 6;
    /// The exact fast path (`[controller] exact_fast_path`): the
    /// unconstrained optimum met every constraint of the QP, so it is the
    /// QP's solution; no QP was solved.
    pub const FAST_PATH: u32 = 7;

    /// The name of a status code, as trajectory.csv's documentation uses it.
    pub fn name(code: u32) -> &'static str {
        match code {
            SOLVED => "solved",
            ALMOST_SOLVED => "almost_solved",
            FAILED => "fallback",
            LQR => "lqr",
            HELD => "held",
            NO_ESTIMATE => "no_estimate",
            LATE_FALLBACK => "late_fallback",
            FAST_PATH => "fast_path",
            _ => "unknown",
        }
    }
}

/// The torque command for [t_k, t_k+1) (controller → scheduler).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend, Pod, Zeroable)]
#[type_name("finepoint::Command::v3")]
pub struct Command {
    /// Control tick k.
    pub tick: u64,
    /// Simulation time t_k, ns.
    pub t_ns: u64,
    /// Commanded body torque, N·m.
    pub torque_b_nm: [f64; 3],
    /// Interior-point iterations of the solve (0 for LQR).
    pub iterations: u32,
    /// One of [`status`].
    pub status: u32,
    /// 1 when the LQR fallback replaced a failed solve.
    pub fallback: u32,
    /// Padding (always 0).
    pub reserved: u32,
    /// Reaction-wheel motor torque commands, N·m, in the order of the
    /// scenario's wheel set: positive accelerates wheel j about its spin
    /// axis a_j, so the body feels −τ_j a_j. The flight side's wheel
    /// allocation fills them so that the wheels produce `torque_b_nm` less
    /// the magnetorquers' expected torque; all 0 with the ideal torquer.
    pub wheel_torque_nm: [f64; 4],
    /// Magnetorquer dipole command, body frame, A·m² (momentum dumping; 0
    /// without magnetorquers).
    pub dipole_b_am2: [f64; 3],
    /// Solve time measured around the solver call, ns (timing only).
    pub solve_ns: u64,
    /// Controller compute time for this tick, ns (timing only).
    pub compute_ns: u64,
    /// Monotonic clock when the Estimate was received, ns (timing only).
    pub received_mono_ns: u64,
    /// Monotonic clock at publish, ns (timing only).
    pub publish_mono_ns: u64,
}

impl Deterministic for Command {
    const FIELDS: &'static [FieldSpec] = &[
        field("tick", FieldKind::U64, 1),
        field("t_ns", FieldKind::U64, 1),
        field("torque_b_nm", FieldKind::F64, 3),
        field("iterations", FieldKind::U32, 1),
        field("status", FieldKind::U32, 1),
        field("fallback", FieldKind::U32, 1),
        field("wheel_torque_nm", FieldKind::F64, 4),
        field("dipole_b_am2", FieldKind::F64, 3),
    ];
    fn write_deterministic(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.tick.to_le_bytes());
        out.extend_from_slice(&self.t_ns.to_le_bytes());
        put_f64s(out, &self.torque_b_nm);
        out.extend_from_slice(&self.iterations.to_le_bytes());
        out.extend_from_slice(&self.status.to_le_bytes());
        out.extend_from_slice(&self.fallback.to_le_bytes());
        put_f64s(out, &self.wheel_torque_nm);
        put_f64s(out, &self.dipole_b_am2);
    }
}
