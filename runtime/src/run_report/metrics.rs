//! Per-tick pointing and knowledge metrics from truth and estimate. The
//! knowledge metrics exist only for a tick with an estimate of its own
//! ([`estimate_status`]): a stand-in for an estimate that never arrived,
//! or one the filter marked not valid yet, gives zeros that no statistic
//! counts, never numbers computed from an identity quaternion and a zero
//! covariance.
//!
//! The guide star is imaged on the science focal plane, so the science line
//! of sight is the telescope's true boresight, wherever its mount puts it:
//! the pointing and attitude errors are those of the telescope's true frame
//! (q_bn ⊗ mount), and so is the knowledge error — the frame the fine
//! sensor ties the flight side's attitude to. With a perfect mount this is
//! the body frame.

use super::blame::TickBlame;
use crate::scheduler::TickRecord;
use finepoint_plant::frames::{attitude_error_rad, quat_from_rotation_vector, quat_from_wxyz};
use finepoint_sensors::telescope::los_angles_rad;
use nalgebra::{Matrix3, SMatrix, UnitQuaternion, Vector3};

/// What a tick's estimate is: trajectory.csv's `estimate_status` codes.
pub mod estimate_status {
    /// The estimator's estimate for this tick, in time.
    pub const ON_TIME: u32 = 0;
    /// The estimator's estimate for this tick, arrived after the scheduler
    /// stopped waiting for it (paced mode; the command was held): real
    /// values, counted in the statistics.
    pub const LATE: u32 = 1;
    /// No estimate for this tick ever reached the scheduler (paced mode):
    /// the knowledge columns are 0 and no statistic counts the tick.
    pub const NEVER_ARRIVED: u32 = 2;
    /// The estimate arrived but the filter had no valid estimate yet
    /// (valid = 0): as for `NEVER_ARRIVED`.
    pub const NOT_VALID: u32 = 3;

    /// The code's name.
    pub fn name(code: u32) -> &'static str {
        match code {
            ON_TIME => "on_time",
            LATE => "late",
            NEVER_ARRIVED => "never_arrived",
            NOT_VALID => "not_valid",
            _ => "unknown",
        }
    }
}

/// Metrics of one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickMetrics {
    /// What the tick's estimate is ([`estimate_status`]).
    pub estimate_status: u32,
    /// Where the time went, for a late or missed tick (paced mode).
    pub blame: Option<TickBlame>,
    /// True attitude error of the telescope frame relative to the target, rad.
    pub attitude_err_true_rad: Vector3<f64>,
    /// Estimated attitude error relative to the target, rad (0 without an estimate).
    pub attitude_err_est_rad: Vector3<f64>,
    /// True line-of-sight error (the telescope's true boresight to the target), rad.
    pub los_err_rad: f64,
    /// True line-of-sight angles [about z, about −y] of the target, rad.
    pub los_angles_rad: [f64; 2],
    /// Knowledge error: the telescope frame's true attitude relative to the
    /// estimate, rad (0 without an estimate).
    pub knowledge_err_rad: Vector3<f64>,
    /// Normalised estimation error squared over the 15 error states, the
    /// truth taken without the wheels' imbalance jitter (which the filter's
    /// rigid-body states do not describe); 0 without an estimate.
    pub nees: f64,
    /// NEES of the attitude block alone (0 without an estimate).
    pub nees_attitude: f64,
}

impl TickMetrics {
    /// Whether the tick has an estimate of its own (on time or late).
    pub fn has_estimate(&self) -> bool {
        matches!(self.estimate_status, estimate_status::ON_TIME | estimate_status::LATE)
    }
}

/// The `estimate_status` code of tick `r`.
pub fn estimate_status_of(r: &TickRecord) -> u32 {
    let t = &r.timing;
    match () {
        _ if t.estimate_missing && !t.estimate_late => estimate_status::NEVER_ARRIVED,
        _ if r.estimate.valid == 0 => estimate_status::NOT_VALID,
        _ if t.estimate_late => estimate_status::LATE,
        _ => estimate_status::ON_TIME,
    }
}

/// How the truth is expressed in the flight side's state definitions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthFrame {
    /// The telescope's true frame in the body frame.
    pub telescope_mount: UnitQuaternion<f64>,
    /// J_flight · J_true⁻¹: the true external torque in the filter's torque
    /// units (its model accelerates the body by J_flight⁻¹ τ̂; the identity
    /// when the flight model's inertia is the truth).
    pub torque_map: Matrix3<f64>,
}

/// Metrics for tick `k` (`prev_disturbance` is the true torque at t_k−1 for
/// τ̇; `frame` maps the truth into the flight side's definitions); no blame
/// (the running statistics add it).
pub fn tick_metrics(
    r: &TickRecord,
    q_target: &UnitQuaternion<f64>,
    target_n: &Vector3<f64>,
    frame: &TruthFrame,
    prev_disturbance: Option<Vector3<f64>>,
    dt_s: f64,
) -> TickMetrics {
    let q_true = r.truth.q_bn * frame.telescope_mount;
    let s_b = q_true.inverse_transform_vector(target_n);
    let los_err_rad = (s_b.y.hypot(s_b.z)).atan2(s_b.x);
    let truth_only = TickMetrics {
        estimate_status: estimate_status_of(r),
        blame: None,
        attitude_err_true_rad: attitude_error_rad(q_target, &q_true),
        attitude_err_est_rad: Vector3::zeros(),
        los_err_rad,
        los_angles_rad: los_angles_rad(&s_b),
        knowledge_err_rad: Vector3::zeros(),
        nees: 0.0,
        nees_attitude: 0.0,
    };
    if !truth_only.has_estimate() {
        return truth_only;
    }
    let q_est = quat_from_wxyz(r.estimate.q_bn);
    let dtheta = attitude_error_rad(&q_est, &q_true);
    // The filter's states describe the rigid body without the wheels'
    // imbalance jitter: its consistency is judged against that part.
    let q_mean = r.truth.q_bn * quat_from_rotation_vector(&-r.truth.jitter_angle_b_rad) * frame.telescope_mount;
    let dtheta_mean = attitude_error_rad(&q_est, &q_mean);
    let tau_rate = prev_disturbance.map(|p| (r.truth.disturbance_b_nm - p) / dt_s).unwrap_or_default();
    let est = &r.estimate;
    let blocks = [
        dtheta_mean,
        r.truth.omega_b_rad_s - r.truth.jitter_rate_b_rad_s - Vector3::from(est.omega_b_rad_s),
        r.truth.gyro_bias_rad_s - Vector3::from(est.gyro_bias_rad_s),
        frame.torque_map * r.truth.disturbance_b_nm - Vector3::from(est.torque_b_nm),
        frame.torque_map * tau_rate - Vector3::from(est.torque_rate_b_nm_s),
    ];
    let mut e = SMatrix::<f64, 15, 1>::zeros();
    for (b, v) in blocks.iter().enumerate() {
        e.fixed_rows_mut::<3>(3 * b).copy_from(v);
    }
    let p = SMatrix::<f64, 15, 15>::from_row_slice(&est.covariance);
    let nees = p.cholesky().map(|c| e.dot(&c.solve(&e))).unwrap_or(f64::NAN);
    let pa = p.fixed_view::<3, 3>(0, 0).into_owned();
    let nees_attitude = pa.cholesky().map(|c| dtheta_mean.dot(&c.solve(&dtheta_mean))).unwrap_or(f64::NAN);
    TickMetrics {
        attitude_err_est_rad: attitude_error_rad(q_target, &q_est),
        knowledge_err_rad: dtheta,
        nees,
        nees_attitude,
        ..truth_only
    }
}
