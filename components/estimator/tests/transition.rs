//! Guards the first-order discretisation of the error dynamics
//! (`Transition`): at ω = 0 it is the closed-form polynomial of the
//! nilpotent chain τ̇ → τ → ω → θ; at a small rate it agrees with Van Loan's
//! exact discretisation to second order in ‖ω‖·dt, far better than
//! ignoring the rate would; above the configured rate it is exact.

use finepoint_estimator::{discretize, error_dynamics, ProcessNoise, Transition, N};
use nalgebra::{Matrix3, SMatrix, Vector3};

fn inertia() -> Matrix3<f64> {
    // A full (non-diagonal) inertia, so every gyroscopic term is present.
    Matrix3::new(0.0417, 0.002, -0.001, 0.002, 0.0833, 0.0015, -0.001, 0.0015, 0.1083)
}

fn q() -> ProcessNoise {
    ProcessNoise::isotropic(1e-18, 1e-19, 1e-22, 9e-24)
}

fn exact(w: &Vector3<f64>, dt: f64) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    let j = inertia();
    let (f, qc) = error_dynamics(&j, &j.try_inverse().unwrap(), w, &Vector3::zeros(), &q());
    discretize(&f, &qc, dt)
}

fn rel(a: &SMatrix<f64, N, N>, b: &SMatrix<f64, N, N>) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn at_zero_rate_it_is_the_closed_form_chain() {
    let (j, dt) = (inertia(), 0.5);
    let ji = j.try_inverse().unwrap();
    let mut t = Transition::new(&j, &ji, q(), dt, 1e-4);
    let (phi, _) = t.at(&Vector3::zeros(), &Vector3::zeros());
    // e^{F dt} with F nilpotent: θ ← ω dt, θ ← τ J⁻¹dt²/2, θ ← τ̇ J⁻¹dt³/6,
    // ω ← τ J⁻¹dt, ω ← τ̇ J⁻¹dt²/2, τ ← τ̇ dt; identity on the diagonal.
    let mut want = SMatrix::<f64, N, N>::identity();
    let i3 = Matrix3::<f64>::identity();
    want.fixed_view_mut::<3, 3>(0, 3).copy_from(&(i3 * dt));
    want.fixed_view_mut::<3, 3>(0, 9).copy_from(&(ji * dt * dt / 2.0));
    want.fixed_view_mut::<3, 3>(0, 12).copy_from(&(ji * dt.powi(3) / 6.0));
    want.fixed_view_mut::<3, 3>(3, 9).copy_from(&(ji * dt));
    want.fixed_view_mut::<3, 3>(3, 12).copy_from(&(ji * dt * dt / 2.0));
    want.fixed_view_mut::<3, 3>(9, 12).copy_from(&(i3 * dt));
    assert!(rel(&phi, &want) < 1e-14, "{}", rel(&phi, &want));
}

#[test]
fn first_order_in_rate_matches_van_loan() {
    let (j, dt) = (inertia(), 1.0);
    let ji = j.try_inverse().unwrap();
    let mut t = Transition::new(&j, &ji, q(), dt, 1e-4);
    let (phi0, qd0) = exact(&Vector3::zeros(), dt);
    for (k, mag) in [1e-7, 1e-6, 1e-5, 1e-4].into_iter().enumerate() {
        let dir = Vector3::new(0.3 + k as f64, -0.7, 0.5 * k as f64 - 0.2).normalize();
        let w = dir * mag;
        assert!(t.is_linearised(&w));
        let (phi, qd) = t.at(&w, &Vector3::zeros());
        let (phi_x, qd_x) = exact(&w, dt);
        // Second order in ‖ω‖dt, plus the derivative's rounding; for Q_d
        // also the ≈ 5e-8 by which Van Loan's own Q_d jumps where the matrix
        // exponential switches its Padé branch (so 1e-8 is what "exact" means).
        let bound = 10.0 * (mag * dt).powi(2) + 1e-12;
        let bound_q = bound + 1e-8;
        assert!(rel(&phi, &phi_x) < bound, "Φ at |ω| = {mag}: {} ≥ {bound}", rel(&phi, &phi_x));
        assert!(rel(&qd, &qd_x) < bound_q, "Q_d at |ω| = {mag}: {} ≥ {bound_q}", rel(&qd, &qd_x));
        // The first-order term is what buys that: dropping the rate is an
        // error of first order, far outside the bound.
        assert!(rel(&phi0, &phi_x) > 100.0 * bound, "Φ(0) at |ω| = {mag}");
        if mag >= 1e-5 {
            assert!(rel(&qd0, &qd_x) > 100.0 * bound_q, "Q_d(0) at |ω| = {mag}");
        }
    }
    // Above the limit: the exact discretisation, bit for bit.
    let w = Vector3::new(2e-4, 0.0, 0.0);
    assert!(!t.is_linearised(&w));
    assert_eq!(t.at(&w, &Vector3::zeros()), exact(&w, dt));
}
