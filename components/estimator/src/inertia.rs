//! What the filter does not know of the inertia, as six states.
//!
//! The flight model's inertia J (what the designers believe) differs from
//! the true one by an error the designers can state but not remove: a few
//! per cent in the principal moments and a few degrees in the principal
//! axes — so the products of inertia are unknown. To first order the true
//! inertia is J + ΔJ(ξ), with six parameters ξ = [ε₁, ε₂, ε₃, φ₁, φ₂, φ₃]:
//!
//! ΔJ(ξ) = V diag(εᵢ Iᵢ) Vᵀ + [φ×] J − J [φ×],
//!
//! εᵢ the fractional error of principal moment Iᵢ (principal axes V), φ a
//! small rotation of the body's principal frame (rad). A commanded torque u
//! then accelerates the body by (J + ΔJ)⁻¹u ≈ J⁻¹(u − ΔJ J⁻¹ u): in the
//! filter's torque units, the command carries the unmodelled torque
//!
//! δτ_u = −ΔJ(ξ) J⁻¹ u = M(u) ξ,
//!
//! linear in ξ ([`InertiaKnowledge::torque_jacobian`]). The filter carries ξ
//! as states with the stated uncertainty as their prior (σ_ε, σ_φ, flight-
//! model keys, never the truth) and no process noise: a constant the
//! commands' variations make observable, and, before it is learnt, the
//! covariance the prediction needs wherever a command acts — the term
//! whose absence let the χ² gate lock the telescope out when a roll command
//! turned the line of sight through an unknown product of inertia.
//!
//! The torque that does not change with the command (−ΔJ J⁻¹ applied to the
//! external torque, and a constant command's share) is indistinguishable
//! from the external torque and is absorbed by the τ state; ξ learns only
//! what the command's variations excite, and that is all the prediction
//! needs.
//!
//! ```
//! use finepoint_estimator::InertiaKnowledge;
//! use nalgebra::{Matrix3, Vector3, SVector};
//! let j = Matrix3::from_diagonal(&Vector3::new(0.0417, 0.0833, 0.1083));
//! let k = InertiaKnowledge::new(&j, 0.10, 10f64.to_radians());
//! // A roll command on a body whose principal frame is turned 5° about y:
//! // the first-order torque error is −ΔJ J⁻¹ u, with ΔJ = [φ×]J − J[φ×].
//! let u = Vector3::new(1e-6, 0.0, 0.0);
//! let xi = SVector::<f64, 6>::new(0.0, 0.0, 0.0, 0.0, 5f64.to_radians(), 0.0);
//! let phi = Vector3::new(0.0, 5f64.to_radians(), 0.0).cross_matrix();
//! let want = -(phi * j - j * phi) * j.try_inverse().unwrap() * u;
//! assert!((k.torque_jacobian(&u) * xi - want).norm() < 1e-15);
//! ```

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// Number of inertia-knowledge states (three moments, three axis angles).
pub const N_INERTIA: usize = 6;

/// The flight model's inertia and its stated uncertainty.
#[derive(Debug, Clone, PartialEq)]
pub struct InertiaKnowledge {
    /// ∂ΔJ/∂ξₖ for each of the six parameters (body frame).
    d_inertia: [Matrix3<f64>; N_INERTIA],
    inertia_inv: Matrix3<f64>,
    /// Prior 1σ of each parameter (fraction, fraction, fraction, rad ×3).
    sigma: SVector<f64, N_INERTIA>,
}

impl InertiaKnowledge {
    /// For flight-model inertia `inertia` (symmetric positive definite),
    /// believed to 1σ `moment_sigma` (fraction of each principal moment) and
    /// `axis_sigma_rad` (rotation of the principal frame, per axis).
    pub fn new(inertia: &Matrix3<f64>, moment_sigma: f64, axis_sigma_rad: f64) -> Self {
        let eig = inertia.symmetric_eigen();
        let v = eig.eigenvectors;
        let mut d_inertia = [Matrix3::zeros(); N_INERTIA];
        for i in 0..3 {
            let mut d = Matrix3::zeros();
            d[(i, i)] = eig.eigenvalues[i];
            d_inertia[i] = v * d * v.transpose();
            let e = Vector3::ith(i, 1.0).cross_matrix();
            d_inertia[3 + i] = e * inertia - inertia * e;
        }
        let inertia_inv = inertia.try_inverse().unwrap_or_else(Matrix3::zeros);
        let sigma = SVector::<f64, N_INERTIA>::from_column_slice(&[
            moment_sigma,
            moment_sigma,
            moment_sigma,
            axis_sigma_rad,
            axis_sigma_rad,
            axis_sigma_rad,
        ]);
        Self { d_inertia, inertia_inv, sigma }
    }

    /// The prior 1σ of ξ.
    pub fn sigma(&self) -> &SVector<f64, N_INERTIA> {
        &self.sigma
    }

    /// Whether any uncertainty is stated (else the states stay at zero).
    pub fn is_uncertain(&self) -> bool {
        self.sigma.iter().any(|s| *s > 0.0)
    }

    /// M(u): the unmodelled torque of command `u` (N·m) per unit ξ,
    /// δτ_u = M(u) ξ (N·m).
    pub fn torque_jacobian(&self, u_b_nm: &Vector3<f64>) -> SMatrix<f64, 3, N_INERTIA> {
        let a = self.inertia_inv * u_b_nm;
        let mut m = SMatrix::<f64, 3, N_INERTIA>::zeros();
        for (k, d) in self.d_inertia.iter().enumerate() {
            m.set_column(k, &(-d * a));
        }
        m
    }

    /// The torque effectiveness E(ξ) = I + G(ξ), G u = M(u) ξ: the body
    /// responds to command u as the flight model's inertia would to E u.
    pub fn effectiveness(&self, xi: &SVector<f64, N_INERTIA>) -> Matrix3<f64> {
        let mut e = Matrix3::identity();
        for (k, d) in self.d_inertia.iter().enumerate() {
            e -= d * self.inertia_inv * xi[k];
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    /// Against the exact torque error of a finite, small inertia error:
    /// J (J_true⁻¹ − J⁻¹) u, J_true = R (V diag((1+ε)I) Vᵀ) Rᵀ. The first-order
    /// model must agree to second order in ξ.
    #[test]
    fn first_order_torque_error_matches_the_exact_one() {
        let j = Matrix3::new(0.05, 0.004, -0.002, 0.004, 0.08, 0.003, -0.002, 0.003, 0.11);
        let k = InertiaKnowledge::new(&j, 0.1, 0.1);
        let u = Vector3::new(1e-6, -2e-6, 0.5e-6);
        for scale in [1e-2, 1e-3] {
            let xi = SVector::<f64, 6>::new(0.3, -0.2, 0.1, 0.2, -0.1, 0.3) * scale;
            let eig = j.symmetric_eigen();
            let moments =
                Matrix3::from_diagonal(&eig.eigenvalues.component_mul(&Vector3::new(1.0 + xi[0], 1.0 + xi[1], 1.0 + xi[2])));
            let r = UnitQuaternion::from_scaled_axis(Vector3::new(xi[3], xi[4], xi[5])).to_rotation_matrix().into_inner();
            let j_true = r * eig.eigenvectors * moments * eig.eigenvectors.transpose() * r.transpose();
            let exact = j * (j_true.try_inverse().unwrap() - j.try_inverse().unwrap()) * u;
            let err = (k.torque_jacobian(&u) * xi - exact).norm();
            // Second order: the residual shrinks with the square of ξ.
            assert!(err < 3.0 * scale * exact.norm(), "scale {scale}: {err:e} vs {:e}", exact.norm());
        }
    }
}
