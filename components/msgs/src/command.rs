//! [`Command`]: the torque command for [t_k, t_k+1) (controller →
//! scheduler), and the solver status codes it carries.

use crate::deterministic::{field, put_f64s, Deterministic, FieldKind, FieldSpec};
use bytemuck::{Pod, Zeroable};
use iceoryx2::prelude::ZeroCopySend;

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
#[type_name("finepoint::Command::v4")]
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
