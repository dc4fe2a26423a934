//! The LQR law u = −K x − τ̂_mid, with K from the DARE; the MPC's terminal
//! cost, its fallback, and a controller of its own.

use crate::config::ControllerConfig;
use crate::dare::{solve_dare, DareError};
use crate::model::PointingModel;
use nalgebra::{Matrix3, SMatrix, Vector3};

/// What a control law sees each tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlInput {
    /// Attitude error of the estimate relative to the target, body frame, rad.
    pub theta_err_rad: Vector3<f64>,
    /// Estimated body rate, rad/s.
    pub omega_b_rad_s: Vector3<f64>,
    /// Estimated external torque, N·m.
    pub torque_hat_b_nm: Vector3<f64>,
    /// Estimated external torque rate, N·m/s.
    pub torque_rate_hat_b_nm_s: Vector3<f64>,
}

impl ControlInput {
    /// An attitude error with no rate and no disturbance.
    pub fn at_rest(theta_err_rad: Vector3<f64>) -> Self {
        Self {
            theta_err_rad,
            omega_b_rad_s: Vector3::zeros(),
            torque_hat_b_nm: Vector3::zeros(),
            torque_rate_hat_b_nm_s: Vector3::zeros(),
        }
    }

    /// The state x = [θ_err, ω].
    pub fn state(&self) -> SMatrix<f64, 6, 1> {
        let t = self.theta_err_rad;
        let w = self.omega_b_rad_s;
        SMatrix::<f64, 6, 1>::from_column_slice(&[t.x, t.y, t.z, w.x, w.y, w.z])
    }

    /// The estimated disturbance averaged over step k of the horizon (period `dt_s`).
    pub fn disturbance_at(&self, k: usize, dt_s: f64) -> Vector3<f64> {
        self.torque_hat_b_nm + self.torque_rate_hat_b_nm_s * ((k as f64 + 0.5) * dt_s)
    }
}

/// LQR gain and Riccati solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Lqr {
    /// Gain K (3 × 6).
    pub k: SMatrix<f64, 3, 6>,
    /// DARE solution P (6 × 6).
    pub p: SMatrix<f64, 6, 6>,
    limit_nm: f64,
    dt_s: f64,
}

impl Lqr {
    /// Solve the DARE for the model and weights of `cfg`.
    pub fn new(model: &PointingModel, cfg: &ControllerConfig) -> Result<Self, DareError> {
        Self::with_weights(model, &cfg.q(), &cfg.r(), cfg.torque_limit_nm)
    }

    /// Solve the DARE for explicit Q, R.
    pub fn with_weights(
        model: &PointingModel,
        q: &SMatrix<f64, 6, 6>,
        r: &Matrix3<f64>,
        limit_nm: f64,
    ) -> Result<Self, DareError> {
        let p = solve_dare(&model.a, &model.b, q, r)?;
        let bt_p = model.b.transpose() * p;
        let k = (r + bt_p * model.b).try_inverse().ok_or(DareError::Singular)? * bt_p * model.a;
        Ok(Self { k, p, limit_nm, dt_s: model.dt_s })
    }

    /// The unsaturated law −K x − τ̂ (first-step average).
    pub fn control_unsaturated(&self, inp: &ControlInput) -> Vector3<f64> {
        -(self.k * inp.state()) - inp.disturbance_at(0, self.dt_s)
    }

    /// The law, clamped per axis to the torque limit.
    pub fn control(&self, inp: &ControlInput) -> Vector3<f64> {
        self.control_unsaturated(inp).map(|u| u.clamp(-self.limit_nm, self.limit_nm))
    }
}
