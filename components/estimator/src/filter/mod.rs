//! The MEKF state, its initialisation and its measurement step; the
//! propagation is in `propagate`.

mod gating;
mod propagate;

use crate::acquisition::reset_line_of_sight;
use crate::config::{MekfConfig, SensorModel};
use crate::drift::DriftWindow;
use crate::error::EstimatorError;
use crate::gate::{chi_square_threshold, GateThresholds, RejectedFlags, Rejections};
use crate::inertia::{InertiaKnowledge, N_INERTIA};
use crate::input::TorqueInput;
use crate::jump::jump_covariance;
use crate::means::PeriodMeans;
use crate::model::{ProcessNoise, ALIGN, N, XI};
use crate::transition::Transition;
use crate::update::{fuse_gated, Fused, Row};
use finepoint_plant::attitude::RigidBody;
use finepoint_plant::validate::{positive, ConfigError};
use nalgebra::{Matrix3, SMatrix, SVector, UnitQuaternion, Vector3};

/// One tick's measurements; `None` means "not available this tick".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurements {
    /// Gyro rate, body frame, rad/s.
    pub gyro_rad_s: Option<Vector3<f64>>,
    /// Star tracker attitude q̃_bn.
    pub star_tracker_q_bn: Option<UnitQuaternion<f64>>,
    /// Telescope line-of-sight angles, rad (`None` when flagged invalid).
    pub telescope_los_rad: Option<[f64; 2]>,
    /// The torque command over the period that just ended, with its switch
    /// instant: the command the actuator reports, not the torque the plant
    /// applied (see [`TorqueInput`]). Ignored on the step that initialises.
    pub commanded_torque: TorqueInput,
}

/// The estimate after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateEstimate {
    /// Attitude q̂_bn.
    pub q_bn: UnitQuaternion<f64>,
    /// Body rate, rad/s.
    pub omega_b_rad_s: Vector3<f64>,
    /// Gyro bias, rad/s.
    pub gyro_bias_rad_s: Vector3<f64>,
    /// External torque, N·m.
    pub torque_b_nm: Vector3<f64>,
    /// External torque rate, N·m/s.
    pub torque_rate_b_nm_s: Vector3<f64>,
    /// Inertia-knowledge error ξ = [ε₁, ε₂, ε₃ (fractions of the principal
    /// moments), φ (rad, rotation of the principal frame)], module `inertia`.
    pub inertia_error: SVector<f64, N_INERTIA>,
    /// The star tracker's alignment M̂ relative to the telescope-defined body
    /// frame: the tracker measures q_bn ⊗ M (identity: mounted as believed).
    pub star_tracker_alignment: UnitQuaternion<f64>,
}

/// The filter.
#[derive(Debug, Clone)]
pub struct Mekf {
    model: SensorModel,
    cfg: MekfConfig,
    body: RigidBody,
    inertia_inv: Matrix3<f64>,
    dt_s: f64,
    x: StateEstimate,
    p: SMatrix<f64, N, N>,
    initialised: bool,
    steps: u64,
    gates: GateThresholds,
    rejections: Rejections,
    last_rejected: RejectedFlags,
    /// The last propagated period's mean star direction and rate, what the
    /// telescope's exposure and an integrating gyro see (module `means`).
    means: Option<PeriodMeans>,
    /// Consecutive rejections of [star tracker, telescope].
    consecutive_rejections: [u32; 2],
    /// Φ(ω̂) and Q_d(ω̂) of one period.
    transition: Transition,
    /// Step of the last valid telescope sample, fused or not (`None`: never).
    last_telescope_step: Option<u64>,
    /// Acquisition resets applied since the filter was built.
    acquisition_resets: u64,
    /// Step of the last acquisition reset (`None`: none yet).
    acquisition_step: Option<u64>,
    /// Covariance of the gate's largest disturbance jump, a step of
    /// `disturbance_jump_nm` two periods old (`jump`); zero when off.
    jump_cov: SMatrix<f64, N, N>,
    /// The stated inertia uncertainty and the command's torque error per ξ.
    inertia: InertiaKnowledge,
    /// The telescope's recent normalised innovations (module `drift`).
    drift: DriftWindow,
    /// Stored wheel momentum, body frame, N·m·s ([`Mekf::set_wheel_momentum`]).
    wheel_momentum_b_nms: Vector3<f64>,
}

/// Which sensor a measurement row came from (the gate to apply).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    Gyro,
    StarTracker,
    Telescope,
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl Mekf {
    /// A filter for sensors `model`, tuning `cfg`, stepped every `dt_s` seconds.
    pub fn new(model: SensorModel, cfg: MekfConfig, dt_s: f64) -> Result<Self, EstimatorError> {
        cfg.validate().map_err(|e| e.under("estimator"))?;
        positive("control_period_s", dt_s)?;
        let body = RigidBody::new(model.inertia_b_kg_m2)
            .map_err(|_| ConfigError::new("spacecraft.inertia", "matrix", "symmetric positive definite"))?;
        let inertia_inv = model.inertia_b_kg_m2.try_inverse().expect("positive definite inertia inverts");
        let x = StateEstimate {
            q_bn: UnitQuaternion::identity(),
            omega_b_rad_s: Vector3::zeros(),
            gyro_bias_rad_s: Vector3::zeros(),
            torque_b_nm: Vector3::zeros(),
            torque_rate_b_nm_s: Vector3::zeros(),
            inertia_error: SVector::zeros(),
            star_tracker_alignment: UnitQuaternion::identity(),
        };
        let inertia = InertiaKnowledge::new(&model.inertia_b_kg_m2, model.inertia_moment_sigma, model.inertia_axis_sigma_rad);
        // The probabilities are validated, so the quantiles exist.
        let gates = GateThresholds {
            star_tracker_d2: chi_square_threshold(3, cfg.star_tracker_gate_probability).expect("validated probability"),
            telescope_d2: chi_square_threshold(2, cfg.telescope_gate_probability).expect("validated probability"),
        };
        let noise = ProcessNoise {
            rate_b: Matrix3::from_diagonal_element(cfg.rate_noise_rad_s_per_rts.powi(2))
                + inertia_inv * model.actuator_torque_noise_b * inertia_inv.transpose(),
            bias: model.gyro_sigma_u.powi(2),
            torque: cfg.torque_noise_nm_per_rts.powi(2),
            torque_rate: cfg.torque_rate_noise_nm_s_per_rts.powi(2),
        };
        let transition = Transition::new(&model.inertia_b_kg_m2, &inertia_inv, noise, dt_s, cfg.transition_linear_max_rate_rad_s);
        let drift = DriftWindow::new(
            cfg.drift_window as usize,
            chi_square_threshold(2 * cfg.drift_window.max(1), cfg.drift_probability).expect("validated probability"),
        );
        let jump_cov = jump_covariance(&inertia_inv, cfg.disturbance_jump_nm, cfg.disturbance_jump_ramp_s, 2.0 * dt_s);
        Ok(Self {
            model,
            cfg,
            body,
            inertia_inv,
            dt_s,
            x,
            p: SMatrix::zeros(),
            initialised: false,
            steps: 0,
            gates,
            rejections: Rejections::default(),
            last_rejected: RejectedFlags::default(),
            means: None,
            consecutive_rejections: [0; 2],
            transition,
            last_telescope_step: None,
            acquisition_resets: 0,
            acquisition_step: None,
            jump_cov,
            inertia,
            wheel_momentum_b_nms: Vector3::zeros(),
            drift,
        })
    }

    /// The χ² thresholds the star tracker and telescope are gated with.
    pub fn gate_thresholds(&self) -> GateThresholds {
        self.gates
    }

    /// Measurements the χ² gate has rejected since the filter was built.
    pub fn rejections(&self) -> Rejections {
        self.rejections
    }

    /// Which measurements the χ² gate rejected in the last step.
    pub fn last_rejected(&self) -> RejectedFlags {
        self.last_rejected
    }

    /// Telescope samples applied as an acquisition reset of the line of
    /// sight (the first valid one, and the first after each loss of
    /// `acquisition_reset_after_s`), see `MekfConfig::acquisition_reset`.
    pub fn acquisition_resets(&self) -> u64 {
        self.acquisition_resets
    }

    /// Whether the next valid telescope sample is an acquisition reset.
    fn acquiring(&self) -> bool {
        self.cfg.acquisition_reset
            && self.last_telescope_step.is_none_or(|k| (self.steps - k) as f64 * self.dt_s >= self.cfg.acquisition_reset_after_s)
    }

    /// Whether the telescope's gate still allows for the acquisition floor after the last
    /// acquisition reset (`acquisition_window_s`).
    fn in_acquisition_window(&self) -> bool {
        self.acquisition_step.is_some_and(|k| ((self.steps - k) as f64) * self.dt_s < self.cfg.acquisition_window_s)
    }

    /// Whether the first measurements have initialised the filter.
    pub fn is_initialised(&self) -> bool {
        self.initialised
    }

    /// The current estimate.
    pub fn estimate(&self) -> &StateEstimate {
        &self.x
    }

    /// The error-state covariance over [δθ, δω, δb, δτ, δτ̇].
    pub fn covariance(&self) -> &SMatrix<f64, N, N> {
        &self.p
    }

    /// Set the wheels' stored momentum h_w (body frame, N·m·s, from the
    /// tachometers and the flight model's wheel set) for the next steps: the
    /// error dynamics carry its gyroscopic coupling (module `model`; the
    /// nominal propagation leaves −ω × h_w out because the wheel commands
    /// cancel it at the estimated rate and the reported command includes
    /// that).
    pub fn set_wheel_momentum(&mut self, h_b_nms: Vector3<f64>) {
        self.wheel_momentum_b_nms = h_b_nms;
    }

    /// The torque effectiveness of the current inertia-knowledge estimate
    /// (module `inertia`): the body responds to command u as the flight
    /// model's inertia would to E u.
    pub fn torque_effectiveness(&self) -> Matrix3<f64> {
        self.inertia.effectiveness(&self.x.inertia_error)
    }

    /// The sensor model the filter assumes.
    pub fn model(&self) -> &SensorModel {
        &self.model
    }

    fn gyro_var(&self) -> f64 {
        let m = &self.model;
        m.gyro_sigma_v.powi(2) / self.dt_s + m.gyro_sigma_u.powi(2) * self.dt_s / 12.0
    }

    /// Initialise from the first star-tracker and gyro sample (bias, torque
    /// and its rate start at zero with their configured uncertainty).
    fn initialise(&mut self, m: &Measurements) -> bool {
        let (Some(q), Some(w)) = (m.star_tracker_q_bn, m.gyro_rad_s) else { return false };
        let sb2 = (self.cfg.initial_bias_sigma_deg_h.to_radians() / 3600.0).powi(2);
        self.x.q_bn = q;
        self.x.omega_b_rad_s = w;
        let mut p = SMatrix::<f64, N, N>::zeros();
        p.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.model.star_tracker_cov_b);
        for i in 0..3 {
            // ω̂ = ω̃ − b̂ with b̂ = 0: δω = −b − noise, δb = b.
            p[(3 + i, 3 + i)] = self.gyro_var() + sb2;
            p[(6 + i, 6 + i)] = sb2;
            p[(3 + i, 6 + i)] = -sb2;
            p[(6 + i, 3 + i)] = -sb2;
            p[(9 + i, 9 + i)] = self.cfg.initial_torque_sigma_nm.powi(2);
            p[(12 + i, 12 + i)] = self.cfg.initial_torque_rate_sigma_nm_s.powi(2);
        }
        for (i, s) in self.inertia.sigma().iter().enumerate() {
            p[(XI + i, XI + i)] = s * s;
        }
        // q̂ = q̃ = q ⊗ δq(δm + v): the attitude error carries the alignment's.
        let sm2 = self.model.star_tracker_alignment_sigma_rad.powi(2);
        for i in 0..3 {
            p[(ALIGN + i, ALIGN + i)] = sm2;
            p[(i, i)] += sm2;
            p[(i, ALIGN + i)] = -sm2;
            p[(ALIGN + i, i)] = -sm2;
        }
        self.p = p;
        self.initialised = true;
        true
    }

    /// One filter step: propagate from the previous tick (unless this is the
    /// first), then fuse every available measurement in the order gyro, star
    /// tracker, telescope; the star tracker and the telescope each pass a χ²
    /// gate on their innovation first ([`Mekf::last_rejected`]).
    pub fn step(&mut self, m: &Measurements) -> Result<&StateEstimate, EstimatorError> {
        self.steps += 1;
        let step = self.steps;
        self.last_rejected = RejectedFlags::default();
        m.commanded_torque.check(self.dt_s, step)?;
        let mut rows: [Option<(Source, Row)>; 3] = [None; 3];
        let mut acquiring = false;
        if !self.initialised {
            if !self.initialise(m) {
                return Ok(&self.x);
            }
            // The gyro and star tracker set the initial state; only the
            // telescope is new information now.
        } else {
            self.propagate(&m.commanded_torque);
            if let Some(w) = m.gyro_rad_s {
                let row = match (self.model.gyro_integrating, &self.means) {
                    (true, Some(means)) => Row::gyro_mean(&self.x, &w, self.gyro_var(), means),
                    _ => Row::gyro(&self.x, &w, self.gyro_var()),
                };
                rows[0] = Some((Source::Gyro, row));
            }
            if let Some(q) = m.star_tracker_q_bn {
                rows[1] = Some((Source::StarTracker, Row::star_tracker(&self.x, &q, &self.model.star_tracker_cov_b)));
            }
        }
        if let Some(los) = m.telescope_los_rad {
            // Acquisition is decided before this sample counts as seen.
            acquiring = self.acquiring();
            self.last_telescope_step = Some(step);
            // Before the first propagation the sample is instantaneous.
            let row = Row::telescope(&self.x, &self.model.guide_star_n, los, self.model.telescope_sigma_rad, self.means.as_ref());
            rows[2] = Some((Source::Telescope, row));
        }
        if rows.iter().flatten().any(|(_, r)| !finite(r.residuals())) {
            return Err(EstimatorError::NonFinite { what: "measurement", step });
        }
        let mut dx = SMatrix::<f64, N, 1>::zeros();
        let mut fused_any = false;
        for (source, row) in rows.iter().flatten() {
            let fused = match source {
                Source::Gyro => fuse_gated(&mut self.p, &mut dx, row, f64::INFINITY),
                Source::Telescope if acquiring => reset_line_of_sight(&mut self.p, &mut dx, row).map(|()| {
                    self.acquisition_resets += 1;
                    self.acquisition_step = Some(step);
                    self.consecutive_rejections[1] = 0;
                    Fused::Accepted
                }),
                Source::StarTracker | Source::Telescope => self.fuse_gated_sensor(*source, &mut dx, row),
            }
            .ok_or(EstimatorError::Singular { step })?;
            fused_any |= fused == Fused::Accepted;
        }
        if fused_any {
            self.reset(&dx);
        }
        if !finite(self.p.as_slice()) || !finite(self.x.q_bn.coords.as_slice()) {
            return Err(EstimatorError::NonFinite { what: "state", step });
        }
        Ok(&self.x)
    }

    /// Move the error estimate into the nominal state.
    fn reset(&mut self, dx: &SMatrix<f64, N, 1>) {
        let dtheta = Vector3::new(dx[0], dx[1], dx[2]);
        self.x.q_bn *= UnitQuaternion::from_scaled_axis(dtheta);
        self.x.omega_b_rad_s += Vector3::new(dx[3], dx[4], dx[5]);
        self.x.gyro_bias_rad_s += Vector3::new(dx[6], dx[7], dx[8]);
        self.x.torque_b_nm += Vector3::new(dx[9], dx[10], dx[11]);
        self.x.torque_rate_b_nm_s += Vector3::new(dx[12], dx[13], dx[14]);
        self.x.inertia_error += dx.fixed_view::<N_INERTIA, 1>(XI, 0);
        self.x.star_tracker_alignment *= UnitQuaternion::from_scaled_axis(Vector3::new(dx[ALIGN], dx[ALIGN + 1], dx[ALIGN + 2]));
    }
}
