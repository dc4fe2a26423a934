//! The linearised error dynamics and their exact discretisation (Van Loan).
//!
//! δθ̇ = −[ω×]δθ + δω
//! δω̇ = J⁻¹([(Jω)×] − [ω×]J) δω + J⁻¹ δτ + w_ω
//! δḃ = w_b,  δτ̇ = δτ̇-state + w_τ,  δτ̈ = w_τ̇,  ξ̇ = 0,  δṁ = 0
//!
//! The inertia-knowledge states ξ (module `inertia`) enter the rate only
//! through the command, δω̇ += J⁻¹ M(u) ξ; that column depends on the
//! command, not on the body rate, and is added per period by the filter
//! (`Mekf::propagate`), so F here carries ξ as constants.

use nalgebra::{Matrix3, SMatrix, Vector3};

/// Error-state dimension: [δθ, δω, δb, δτ, δτ̇] (15), the six
/// inertia-knowledge states ξ and the star tracker's alignment δm (3).
pub const N: usize = 24;

/// First index of the inertia-knowledge states ξ in the error state.
pub const XI: usize = 15;

/// First index of the star-tracker alignment error δm: the rotation of the
/// star tracker's true frame from the one the filter believes, relative to
/// the telescope (a constant; module `update`, `Row::star_tracker`).
pub const ALIGN: usize = 21;

/// The process-noise spectral densities of the error state's driven blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProcessNoise {
    /// Angular-acceleration noise on δω, (rad/s)²/s, a full 3×3 density:
    /// the unmodelled dynamics (isotropic) plus the actuators' white torque
    /// noise mapped through J⁻¹ (anisotropic).
    pub rate_b: Matrix3<f64>,
    /// Gyro rate random walk on δb, (rad/s)²/s per axis.
    pub bias: f64,
    /// Torque random walk on δτ, (N·m)²/s per axis.
    pub torque: f64,
    /// Torque-rate random walk on δτ̇, (N·m/s)²/s per axis.
    pub torque_rate: f64,
}

impl ProcessNoise {
    /// The same density on every axis of each block ω, b, τ, τ̇ (the
    /// attitude error has no direct noise).
    pub fn isotropic(rate: f64, bias: f64, torque: f64, torque_rate: f64) -> Self {
        Self { rate_b: Matrix3::from_diagonal_element(rate), bias, torque, torque_rate }
    }
}

/// Continuous error dynamics F and process noise spectral density Q_c at
/// body rate `omega`, with stored wheel momentum `h_b_nms` (body frame,
/// N·m·s): J ω̇ = τ − ω × (J ω + h), the gyroscopic coupling the wheels'
/// commands cancel at the estimated rate (`WheelCommander`), so the error
/// keeps δω̇ ∋ J⁻¹ [h×] δω.
pub fn error_dynamics(
    inertia: &Matrix3<f64>,
    inertia_inv: &Matrix3<f64>,
    omega: &Vector3<f64>,
    h_b_nms: &Vector3<f64>,
    noise: &ProcessNoise,
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    let mut f = SMatrix::<f64, N, N>::zeros();
    let wx = omega.cross_matrix();
    let hx = (inertia * omega + h_b_nms).cross_matrix();
    f.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-wx));
    f.fixed_view_mut::<3, 3>(0, 3).copy_from(&Matrix3::identity());
    f.fixed_view_mut::<3, 3>(3, 3).copy_from(&(inertia_inv * (hx - wx * inertia)));
    f.fixed_view_mut::<3, 3>(3, 9).copy_from(inertia_inv);
    f.fixed_view_mut::<3, 3>(9, 12).copy_from(&Matrix3::identity());
    let mut qc = SMatrix::<f64, N, N>::zeros();
    // Blocks: θ (no direct noise), ω (full 3×3), b, τ, τ̇; ξ and δm have none.
    qc.fixed_view_mut::<3, 3>(3, 3).copy_from(&noise.rate_b);
    for (block, q) in [(2, noise.bias), (3, noise.torque), (4, noise.torque_rate)] {
        for i in 0..3 {
            qc[(3 * block + i, 3 * block + i)] = q;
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

/// Covariance of a constant unmodelled acceleration of 1σ `sigma_rad_s2`
/// per axis held over `dt`: δω gains a·dt, δθ gains a·dt²/2 (rows/columns
/// θ = 0..3, ω = 3..6; the rest zero).
pub fn constant_acceleration_noise(sigma_rad_s2: &Vector3<f64>, dt: f64) -> SMatrix<f64, N, N> {
    let mut q = SMatrix::<f64, N, N>::zeros();
    for i in 0..3 {
        let s2 = sigma_rad_s2[i] * sigma_rad_s2[i];
        q[(i, i)] = s2 * dt.powi(4) / 4.0;
        q[(i, 3 + i)] = s2 * dt.powi(3) / 2.0;
        q[(3 + i, i)] = s2 * dt.powi(3) / 2.0;
        q[(3 + i, 3 + i)] = s2 * dt * dt;
    }
    q
}
