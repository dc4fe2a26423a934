//! The attitude-error model: θ̇ = ω, J ω̇ = u + τ, discretised exactly with
//! a zero-order hold, A = e^{A_c Δt}, B = ∫₀^Δt e^{A_c s} ds B_c.

use nalgebra::{Matrix3, SMatrix};

/// Discrete pointing model x⁺ = A x + B (u + τ̂), x = [θ_err, ω].
#[derive(Debug, Clone, PartialEq)]
pub struct PointingModel {
    /// State transition (6 × 6).
    pub a: SMatrix<f64, 6, 6>,
    /// Torque input (6 × 3); the disturbance enters through the same matrix.
    pub b: SMatrix<f64, 6, 3>,
    /// Control period, s.
    pub dt_s: f64,
}

impl PointingModel {
    /// Exact ZOH discretisation for inertia `J` at period `dt_s`, through the
    /// exponential of the augmented matrix [[A_c, B_c], [0, 0]].
    pub fn new(inertia_b_kg_m2: &Matrix3<f64>, dt_s: f64) -> Self {
        let j_inv = inertia_b_kg_m2.try_inverse().expect("inertia must be invertible");
        let mut m = SMatrix::<f64, 9, 9>::zeros();
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(Matrix3::identity() * dt_s));
        m.fixed_view_mut::<3, 3>(3, 6).copy_from(&(j_inv * dt_s));
        let e = m.exp();
        Self { a: e.fixed_view::<6, 6>(0, 0).into_owned(), b: e.fixed_view::<6, 3>(0, 6).into_owned(), dt_s }
    }
}
