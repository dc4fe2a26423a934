//! The propagation over one period: the nominal state by RK4 with the
//! commanded torque, the covariance by Φ P Φᵀ + Q_d, with the command's
//! torque error through the inertia-knowledge states (module `inertia`).

use super::Mekf;
use crate::inertia::N_INERTIA;
use crate::input::TorqueInput;
use crate::means::MeansBuilder;
use crate::model::{constant_acceleration_noise, N, XI};
use finepoint_plant::attitude::AttitudeState;
use nalgebra::{SMatrix, UnitQuaternion, Vector3};

impl Mekf {
    /// Propagate the nominal state over one period with the commanded torque
    /// (in its two stretches, the configured RK4 sub-steps shared between
    /// them) corrected by the estimated inertia error, u + M(u) ξ̂, and the
    /// covariance.
    pub(super) fn propagate(&mut self, input: &TorqueInput) {
        let (mut phi, qd) = self.transition.at(&self.x.omega_b_rad_s, &self.wheel_momentum_b_nms);
        let mut s = AttitudeState { q_bn: self.x.q_bn, omega_b_rad_s: self.x.omega_b_rad_s };
        let star_b = |q: &UnitQuaternion<f64>| q.inverse_transform_vector(&self.model.guide_star_n);
        // Trapezoidal mean of the star direction over the period (the exposure).
        let mut exposure = Vector3::zeros();
        let mut rate_mean = Vector3::zeros();
        // ∂(δθ, δω)(T)/∂ξ in torque units (J⁻¹ applied below), and the
        // means' ξ terms.
        let (mut d_theta, mut d_omega) = (SMatrix::<f64, 3, N_INERTIA>::zeros(), SMatrix::<f64, 3, N_INERTIA>::zeros());
        let mut means = MeansBuilder::new(self.dt_s);
        let t = self.dt_s;
        for seg in input.segments(self.dt_s, self.cfg.propagation_substeps as usize) {
            let m = self.inertia.torque_jacobian(&seg.torque_b_nm);
            let command_b_nm = seg.torque_b_nm + m * self.x.inertia_error;
            // A torque error held over [s0, s1) of [0, T), at ω ≈ 0:
            // δω(T) = J⁻¹ d (s1 − s0), δθ(T) = J⁻¹ d ((T − s0)² − (T − s1)²)/2.
            let (s0, s1) = (seg.start_s, seg.start_s + seg.duration_s);
            d_omega += m * seg.duration_s;
            d_theta += m * (0.5 * ((t - s0).powi(2) - (t - s1).powi(2)));
            means.add_stretch(s0, s1, &m);
            let h = seg.duration_s / seg.substeps.max(1) as f64;
            for i in 0..seg.substeps {
                // The external-torque ramp evaluated at the sub-step's midpoint.
                let t_mid = seg.start_s + (i as f64 + 0.5) * h;
                let tau = command_b_nm + self.x.torque_b_nm + self.x.torque_rate_b_nm_s * t_mid;
                let before = star_b(&s.q_bn);
                let rate_before = s.omega_b_rad_s;
                s = self.body.step(&s, &tau, h);
                exposure += (0.5 * h / self.dt_s) * (before + star_b(&s.q_bn));
                rate_mean += (0.5 * h / self.dt_s) * (rate_before + s.omega_b_rad_s);
            }
        }
        if self.wheel_momentum_b_nms == Vector3::zeros() {
            phi.fixed_view_mut::<3, N_INERTIA>(0, XI).copy_from(&(self.inertia_inv * d_theta));
            phi.fixed_view_mut::<3, N_INERTIA>(3, XI).copy_from(&(self.inertia_inv * d_omega));
        } else {
            // With stored momentum the nutation turns the response within
            // the period: take Φ's own response to a constant torque error
            // (the δτ columns) for the period's mean M(u).
            let resp = phi.fixed_view::<6, 3>(0, 9) * (d_omega / t);
            phi.fixed_view_mut::<6, N_INERTIA>(0, XI).copy_from(&resp);
        }
        self.means = Some(means.finish(exposure, rate_mean, &self.inertia_inv));
        self.x.q_bn = s.q_bn;
        self.x.omega_b_rad_s = s.omega_b_rad_s;
        self.x.torque_b_nm += self.x.torque_rate_b_nm_s * self.dt_s;
        self.p = phi * self.p * phi.transpose() + qd + self.command_model_noise(input);
        self.p = 0.5 * (self.p + self.p.transpose());
    }

    /// Process noise of the commanded torque's model error
    /// (`torque_model_uncertainty_pct` of |J⁻¹ū| on every axis).
    fn command_model_noise(&self, input: &TorqueInput) -> SMatrix<f64, N, N> {
        let pct = self.cfg.torque_model_uncertainty_pct;
        if pct == 0.0 {
            return SMatrix::zeros();
        }
        let w = (input.switch_s / self.dt_s).clamp(0.0, 1.0);
        let mean_b_nm = input.previous_b_nm * w + input.current_b_nm * (1.0 - w);
        let a = (self.inertia_inv * mean_b_nm).norm() * pct / 100.0;
        constant_acceleration_noise(&Vector3::repeat(a), self.dt_s)
    }
}
