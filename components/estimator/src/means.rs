//! What the period-averaged sensors see: the telescope's exposure (the mean
//! line of sight over [t − T, t]) and the integrating gyro (the mean rate).
//!
//! The nominal means come from the propagated trajectory (trapezoidal over
//! the RK4 sub-steps). Their error is a linear map of the error state at the
//! end of the period. Going back s from the end, an angular acceleration
//! error a acting over the period moves the angle by ∫₀ˢ (s − r) a(T − r) dr
//! and the rate by −∫₀ˢ a(T − r) dr, so with u = T − r the time from the
//! period's start:
//!
//! mean angle error = δθ − (T/2) δω + (1/T) ∫₀ᵀ a(u) u²/2 du,
//! mean rate error  = δω − (1/T) ∫₀ᵀ a(u) u du,
//!
//! with a(u) = J⁻¹(δτ − (T − u) δτ̇ + M(u_cmd(u)) ξ) (the command's torque
//! error, module `inertia`, over each stretch of the held command): for δτ
//! T²/6 and −T/2, for δτ̇ −T³/24 and +T²/6, for ξ over a stretch [s₀, s₁)
//! (s₁³ − s₀³)/(6T) and −(s₁² − s₀²)/(2T). The angle's acceleration terms
//! matter when a command acts: a 1 µN·m step on the 6U's roll axis moves the
//! exposure's mean by ≈ 0.8″ more than its end-point model says, which a
//! milliarcsecond telescope would otherwise attribute to the wrong states.

use crate::inertia::N_INERTIA;
use crate::model::{N, XI};
use nalgebra::{Matrix3, SMatrix, Vector3};

/// The nominal means of one propagated period and the Jacobians of their
/// errors with respect to the error state at its end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodMeans {
    /// Mean predicted guide-star direction, body frame (what the exposure
    /// integrates).
    pub star_b: Vector3<f64>,
    /// Mean predicted body rate, rad/s (what an integrating gyro measures).
    pub rate_b_rad_s: Vector3<f64>,
    /// ∂(mean attitude error)/∂δx (3 × N).
    pub angle_jacobian: SMatrix<f64, 3, N>,
    /// ∂(mean rate error)/∂δx (3 × N), the gyro bias not included.
    pub rate_jacobian: SMatrix<f64, 3, N>,
}

/// Accumulates the ξ terms stretch by stretch, then builds [`PeriodMeans`].
#[derive(Debug, Clone, Copy)]
pub struct MeansBuilder {
    period_s: f64,
    angle_xi: SMatrix<f64, 3, N_INERTIA>,
    rate_xi: SMatrix<f64, 3, N_INERTIA>,
}

impl MeansBuilder {
    /// For a period of `period_s`.
    pub fn new(period_s: f64) -> Self {
        Self { period_s, angle_xi: SMatrix::zeros(), rate_xi: SMatrix::zeros() }
    }

    /// A stretch [s0, s1) (s from the period's start) whose command has the
    /// torque-error Jacobian `m` (N·m per unit ξ).
    pub fn add_stretch(&mut self, s0: f64, s1: f64, m: &SMatrix<f64, 3, N_INERTIA>) {
        let t = self.period_s;
        self.angle_xi += m * ((s1.powi(3) - s0.powi(3)) / (6.0 * t));
        self.rate_xi -= m * ((s1 * s1 - s0 * s0) / (2.0 * t));
    }

    /// The means, with the nominal mean direction and rate and the flight
    /// model's inverse inertia.
    pub fn finish(&self, star_b: Vector3<f64>, rate_b_rad_s: Vector3<f64>, inertia_inv: &Matrix3<f64>) -> PeriodMeans {
        let t = self.period_s;
        let mut angle = SMatrix::<f64, 3, N>::zeros();
        let mut rate = SMatrix::<f64, 3, N>::zeros();
        let i3 = Matrix3::identity();
        angle.fixed_view_mut::<3, 3>(0, 0).copy_from(&i3);
        angle.fixed_view_mut::<3, 3>(0, 3).copy_from(&(i3 * (-0.5 * t)));
        angle.fixed_view_mut::<3, 3>(0, 9).copy_from(&(inertia_inv * (t * t / 6.0)));
        angle.fixed_view_mut::<3, 3>(0, 12).copy_from(&(inertia_inv * (-t.powi(3) / 24.0)));
        angle.fixed_view_mut::<3, N_INERTIA>(0, XI).copy_from(&(inertia_inv * self.angle_xi));
        rate.fixed_view_mut::<3, 3>(0, 3).copy_from(&i3);
        rate.fixed_view_mut::<3, 3>(0, 9).copy_from(&(inertia_inv * (-0.5 * t)));
        rate.fixed_view_mut::<3, 3>(0, 12).copy_from(&(inertia_inv * (t * t / 6.0)));
        rate.fixed_view_mut::<3, N_INERTIA>(0, XI).copy_from(&(inertia_inv * self.rate_xi));
        PeriodMeans { star_b, rate_b_rad_s, angle_jacobian: angle, rate_jacobian: rate }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed forms against a brute-force double integral of a constant
    /// and a linearly varying acceleration (midpoint rule, 20 000 steps).
    #[test]
    fn acceleration_terms_match_numerical_means() {
        let t = 1.3;
        let n = 20_000;
        let (a0, a1) = (2.0, -0.7); // a(u) = a0 + a1 (u − T): δτ = a0, δτ̇ = a1 (J = I)
        let (mut angle, mut rate) = (0.0, 0.0);
        for k in 0..n {
            let s = (k as f64 + 0.5) * t / n as f64; // back from the end
                                                     // e(T − s) − e_T = ∫₀ˢ (s − r) a(T − r) dr, ω likewise.
            let m = 400;
            let (mut e, mut w) = (0.0, 0.0);
            for j in 0..m {
                let r = (j as f64 + 0.5) * s / m as f64;
                let a = a0 - a1 * r;
                e += (s - r) * a * s / m as f64;
                w -= a * s / m as f64;
            }
            angle += e / n as f64;
            rate += w / n as f64;
        }
        let means = MeansBuilder::new(t).finish(Vector3::x(), Vector3::zeros(), &Matrix3::identity());
        let want_angle = means.angle_jacobian[(0, 9)] * a0 + means.angle_jacobian[(0, 12)] * a1;
        let want_rate = means.rate_jacobian[(0, 9)] * a0 + means.rate_jacobian[(0, 12)] * a1;
        assert!((angle - want_angle).abs() < 1e-6, "{angle} vs {want_angle}");
        assert!((rate - want_rate).abs() < 1e-6, "{rate} vs {want_rate}");
    }
}
