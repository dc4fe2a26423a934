//! [`SensorSample`]: what the sensors measured at t_k (scheduler → estimator).

use crate::deterministic::{field, put_f64s, Deterministic, FieldKind, FieldSpec};
use bytemuck::{Pod, Zeroable};
use iceoryx2::prelude::ZeroCopySend;

/// Sensor samples taken from the plant state at t_k (scheduler → estimator).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, Pod, Zeroable)]
#[type_name("finepoint::SensorSample::v4")]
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
