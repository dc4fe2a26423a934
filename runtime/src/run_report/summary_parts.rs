//! The parts of summary.json below its top level: the controller's and
//! the estimator's summaries, the inertias and the flight model, the
//! alignment, the pointing, the sensors and the process ids.

use serde::Serialize;

/// Solve-time percentiles, µs.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SolveTimes {
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Maximum.
    pub max: f64,
}

/// How the controller's commands were obtained.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MpcSummary {
    /// Ticks solved to full accuracy.
    pub solved: u64,
    /// Ticks solved to reduced accuracy.
    pub almost_solved: u64,
    /// Ticks that fell back to LQR after a failed solve.
    pub fallbacks: u64,
    /// Ticks whose solve reached its budget and fell back to LQR — a late
    /// solve, not a failed one (paced mode only).
    pub late_solve_fallbacks: u64,
    /// Paced mode: the solve budgets of the answered ticks as the scheduler
    /// reckons them (from the estimate's arrival at the controller to the
    /// command's deadline less `timing.publish_margin_s`, at most
    /// `solve_time_limit_s`), µs (null in lockstep: no budget).
    pub solve_budget_us: Option<BudgetUs>,
    /// `[controller] solve_time_limit_s`: the cap on every paced solve, s
    /// (null: none).
    pub solve_time_limit_s: Option<f64>,
    /// `[controller] exact_fast_path`: whether the QP was skipped on ticks
    /// where the unconstrained optimum met every bound.
    pub exact_fast_path: bool,
    /// Ticks the exact fast path answered (no QP solved).
    pub fast_path_taken: u64,
    /// Ticks with no valid estimate yet (zero torque, no law ran).
    pub no_estimate: u64,
    /// `[controller] accept_almost_solved`: whether an AlmostSolved QP was
    /// used (true) or replaced by the LQR law and counted a fallback (false).
    pub accept_almost_solved: bool,
    /// Solve time around the solver call (LQR: the law's evaluation).
    pub solve_us: SolveTimes,
    /// Median interior-point iterations.
    pub iterations_p50: f64,
}

/// Solve budgets, µs.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BudgetUs {
    /// Median.
    pub p50: f64,
    /// Smallest.
    pub min: f64,
}

/// Estimator consistency.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct EstimatorSummary {
    /// Mean 15-state NEES (expected 15 for a consistent filter), over the
    /// ticks with an estimate of their own (trajectory.csv
    /// `estimate_status` 0 or 1).
    pub nees_mean: f64,
    /// Mean attitude-block NEES (expected 3).
    pub nees_attitude_mean: f64,
    /// RMS line-of-sight knowledge error after the settling time, over the
    /// ticks with an estimate of their own, arcsec.
    pub rms_los_knowledge_settled_arcsec: f64,
    /// Measurements the χ² innovation gate rejected, by sensor.
    pub rejected: Rejected,
    /// Measurements that failed the gate but were fused by the lock-out
    /// recovery (`estimator.gate_recovery_after`), by sensor.
    pub gate_recovered: Rejected,
    /// Telescope samples that carried an injected outlier (truth).
    pub telescope_outliers_injected: u64,
    /// Paced mode: ticks whose estimate arrived after the scheduler stopped
    /// waiting for it (their values are the estimator's own, counted).
    pub estimate_late: u64,
    /// Paced mode: ticks whose estimate never arrived (left out of every
    /// estimator statistic).
    pub estimate_never_arrived: u64,
}

/// Rejections by sensor.
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Eq, Default)]
pub struct Rejected {
    /// Telescope samples rejected.
    pub telescope: u64,
    /// Star-tracker samples rejected.
    pub star_tracker: u64,
}

/// The inertia a side of the run used.
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct InertiaSummary {
    /// Inertia, body frame, kg·m², row by row.
    pub inertia_kg_m2: [[f64; 3]; 3],
}

/// What the flight software believed.
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct FlightModelSummary {
    /// Believed inertia, body frame, kg·m², row by row.
    pub inertia_kg_m2: [[f64; 3]; 3],
    /// Torque limit the controller assumed, N·m.
    pub torque_limit_nm: f64,
    /// Star tracker mounting error the filter does not know, arcsec.
    pub star_tracker_misalignment_arcsec: f64,
    /// Telescope mounting error the filter does not know, arcsec.
    pub telescope_misalignment_arcsec: f64,
    /// Computational delay the controller predicts over, s.
    pub compute_delay_s: f64,
}

/// The star tracker's alignment to the telescope: the rotation the flight
/// side does not know and estimates (the tracker measures q ⊗ M).
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct AlignmentSummary {
    /// The true rotation from the telescope's frame to the star tracker's,
    /// rotation vector, arcsec.
    pub true_arcsec: [f64; 3],
    /// The filter's estimate at the last tick, arcsec.
    pub estimated_arcsec: [f64; 3],
    /// The estimate's 1σ per axis at the last tick, arcsec (about the
    /// telescope's boresight, x, only the tracker sees it: its prior stays).
    pub sigma_arcsec: [f64; 3],
}

/// The pointing over the settled window, and how the loop got there.
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct PointingSummary {
    /// Where the settled window starts, s (`[report] settled_after_s`).
    pub settled_after_s: f64,
    /// Ticks in the settled window.
    pub settled_ticks: u64,
    /// RMS line-of-sight error in the settled window, arcsec.
    pub rms_los_arcsec: f64,
    /// 95th percentile of the LOS error in the settled window, arcsec (3 significant figures).
    pub p95_los_arcsec: f64,
    /// 99th percentile, arcsec (3 significant figures).
    pub p99_los_arcsec: f64,
    /// Largest LOS error in the settled window, arcsec (exact).
    pub max_los_arcsec: f64,
    /// Largest LOS error over the whole run, arcsec.
    pub max_los_whole_arcsec: f64,
    /// The settling threshold, arcsec (`[report] settle_threshold_arcsec`).
    pub settle_threshold_arcsec: f64,
    /// First instant after which the LOS error stays below the threshold to
    /// the end, s; null when the last tick is still at or above it.
    pub settling_time_s: Option<f64>,
    /// Ticks whose applied torque sat at the actuator limit on some axis
    /// (reaction wheels: a wheel hit its torque or speed limit).
    pub saturated_ticks: u64,
}

/// The telescope's noise as the run used it.
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct TelescopeSummary {
    /// Per-axis 1σ the plant sampled with, arcsec.
    pub sigma_per_axis_arcsec: f64,
    /// "direct" (`noise.sigma_arcsec`) or "budget" (photon + detector budget).
    pub sigma_origin: String,
    /// Budget only: aperture, mm.
    pub aperture_mm: Option<f64>,
    /// Budget only: guide-star V magnitude.
    pub mag_v: Option<f64>,
    /// Budget only: sample rate = 1 / clock.period_s, Hz (the exposure is its inverse).
    pub rate_hz: Option<f64>,
    /// Half-angle of the field of view, degrees.
    pub fov_half_angle_deg: f64,
}

/// The gyro as the run used it.
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct GyroSummary {
    /// "navigation" or "mems" (then each value below may be overridden).
    pub preset: String,
    /// Angle random walk σ_v, °/√h.
    pub arw_deg_per_rthr: f64,
    /// Rate random walk σ_u, rad/s^1.5.
    pub rrw_rad_per_s1p5: f64,
    /// Initial bias per axis, °/h.
    pub initial_bias_deg_per_h: [f64; 3],
}

/// The sensors as resolved.
#[derive(Debug, Clone, Serialize, PartialEq, Default)]
pub struct SensorsSummary {
    /// Telescope guide-star sensor.
    pub telescope: TelescopeSummary,
    /// Gyro.
    pub gyro: GyroSummary,
}

/// Process ids by node.
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Eq, Default)]
pub struct Processes {
    /// The scheduler (plant and sensors).
    pub scheduler: u32,
    /// The estimator.
    pub estimator: u32,
    /// The controller.
    pub controller: u32,
}

impl Processes {
    /// Every node in this process (threads or direct calls).
    pub fn this_process() -> Self {
        let pid = std::process::id();
        Self { scheduler: pid, estimator: pid, controller: pid }
    }
}
