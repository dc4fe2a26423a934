//! The linearised error dynamics and their exact discretisation (Van Loan).
//!
//! δθ̇ = −[ω×]δθ + δω
//! δω̇ = J⁻¹([(Jω)×] − [ω×]J) δω + J⁻¹ δτ + w_ω
//! δḃ = w_b,  δτ̇ = δτ̇-state + w_τ,  δτ̈ = w_τ̇

use nalgebra::{Matrix3, SMatrix, Vector3};

/// Error-state dimension.
pub const N: usize = 15;

/// Continuous error dynamics F and process noise spectral density Q_c at
/// body rate `omega`.
pub fn error_dynamics(
    inertia: &Matrix3<f64>,
    inertia_inv: &Matrix3<f64>,
    omega: &Vector3<f64>,
    q_diag: [f64; 5],
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    let mut f = SMatrix::<f64, N, N>::zeros();
    let wx = omega.cross_matrix();
    let hx = (inertia * omega).cross_matrix();
    f.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-wx));
    f.fixed_view_mut::<3, 3>(0, 3).copy_from(&Matrix3::identity());
    f.fixed_view_mut::<3, 3>(3, 3).copy_from(&(inertia_inv * (hx - wx * inertia)));
    f.fixed_view_mut::<3, 3>(3, 9).copy_from(inertia_inv);
    f.fixed_view_mut::<3, 3>(9, 12).copy_from(&Matrix3::identity());
    let mut qc = SMatrix::<f64, N, N>::zeros();
    // Blocks: θ (no direct noise), ω, b, τ, τ̇.
    for (block, q) in q_diag.iter().enumerate() {
        for i in 0..3 {
            qc[(3 * block + i, 3 * block + i)] = *q;
        }
    }
    (f, qc)
}

/// Exact discretisation over `dt`: Φ = e^{F dt} and Q_d = ∫ Φ(s) Q_c Φ(s)ᵀ ds
/// by Van Loan's matrix exponential.
pub fn discretize(f: &SMatrix<f64, N, N>, qc: &SMatrix<f64, N, N>, dt: f64) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    let mut m = SMatrix::<f64, { 2 * N }, { 2 * N }>::zeros();
    m.fixed_view_mut::<N, N>(0, 0).copy_from(&(-f * dt));
    m.fixed_view_mut::<N, N>(0, N).copy_from(&(qc * dt));
    m.fixed_view_mut::<N, N>(N, N).copy_from(&(f.transpose() * dt));
    let e = m.exp();
    let phi = e.fixed_view::<N, N>(N, N).transpose();
    let qd = phi * e.fixed_view::<N, N>(0, N);
    (phi, 0.5 * (qd + qd.transpose()))
}
