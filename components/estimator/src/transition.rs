//! The discretised error dynamics of one period, Φ(ω̂) and Q_d(ω̂), cheaply.
//!
//! With the inertia and the period fixed, the continuous model F depends on
//! the estimated body rate ω̂ only, and linearly (the −[ω×] and
//! J⁻¹([(Jω)×] − [ω×]J) blocks). In fine pointing ‖ω̂‖·dt is of order 1e-6,
//! so Φ and Q_d are expanded to first order in ω about ω = 0:
//!
//! Φ(ω) ≈ Φ(0) + Σᵢ ωᵢ ∂Φ/∂ωᵢ,  Q_d(ω) ≈ Q_d(0) + Σᵢ ωᵢ ∂Q_d/∂ωᵢ,
//!
//! with Φ(0), Q_d(0) from Van Loan's exact discretisation and the
//! derivatives by central differences of it (step `h` with h·dt = 1e-5),
//! all computed once when the filter is built. The neglected second-order
//! term is of relative size (‖ω‖·dt)² (tested against the exact Van Loan
//! discretisation; Van Loan's own Q_d moves by ≈ 5e-8 relative where the
//! matrix exponential switches its Padé order or scaling, which bounds how
//! exact "exact" is); above `max_rate` the exact discretisation is computed
//! for the period instead.

use crate::model::{discretize, error_dynamics, ProcessNoise, N};
use nalgebra::{Matrix3, SMatrix, Vector3};

type Mat = SMatrix<f64, N, N>;

/// Φ and Q_d of one period as a first-order function of the body rate,
/// with the exact discretisation as the fallback above `max_rate`.
#[derive(Debug, Clone)]
pub struct Transition {
    inertia: Matrix3<f64>,
    inertia_inv: Matrix3<f64>,
    noise: ProcessNoise,
    dt_s: f64,
    max_rate_rad_s: f64,
    phi0: Mat,
    qd0: Mat,
    dphi: [Mat; 3],
    dqd: [Mat; 3],
    /// The exact Φ(0, h), Q_d(0, h) of the last stored momentum h ≠ 0.
    momentum: Option<(Vector3<f64>, Mat, Mat)>,
}

impl Transition {
    /// Precompute the expansion for inertia `inertia` (and its inverse),
    /// process-noise densities `noise` and period `dt_s`; `max_rate_rad_s`
    /// = 0 means always exact.
    pub fn new(inertia: &Matrix3<f64>, inertia_inv: &Matrix3<f64>, noise: ProcessNoise, dt_s: f64, max_rate_rad_s: f64) -> Self {
        let exact = |w: Vector3<f64>| {
            let (f, qc) = error_dynamics(inertia, inertia_inv, &w, &Vector3::zeros(), &noise);
            discretize(&f, &qc, dt_s)
        };
        let (phi0, mut qd0) = exact(Vector3::zeros());
        let (mut dphi, mut dqd) = ([Mat::zeros(); 3], [Mat::zeros(); 3]);
        if max_rate_rad_s > 0.0 {
            let h = 1e-5 / dt_s;
            let mut qd_mean = Mat::zeros();
            for i in 0..3 {
                let e = Vector3::ith(i, h);
                let (phi_p, qd_p) = exact(e);
                let (phi_m, qd_m) = exact(-e);
                dphi[i] = (phi_p - phi_m) / (2.0 * h);
                dqd[i] = (qd_p - qd_m) / (2.0 * h);
                qd_mean += (qd_p + qd_m) / 6.0;
            }
            // Q_d(0) + O(h²) from the same evaluations: the matrix
            // exponential's Padé order and scaling switch with the norm of
            // its argument, and at ω = 0 exactly Q_d lands on another branch
            // (≈ 2e-8 relative away) than at any ‖ω‖ ≳ 1e-8 rad/s.
            qd0 = qd_mean;
        }
        Self { inertia: *inertia, inertia_inv: *inertia_inv, noise, dt_s, max_rate_rad_s, phi0, qd0, dphi, dqd, momentum: None }
    }

    /// Whether Φ, Q_d at rate `omega` come from the expansion (else exact).
    pub fn is_linearised(&self, omega: &Vector3<f64>) -> bool {
        omega.norm() <= self.max_rate_rad_s
    }

    /// Φ and Q_d at body rate `omega` (rad/s) with stored wheel momentum
    /// `h_b_nms`: the first-order expansion in ω about Φ(0, h) when ‖ω‖ ≤
    /// `max_rate`, else Van Loan's exact discretisation.
    pub fn at(&mut self, omega: &Vector3<f64>, h_b_nms: &Vector3<f64>) -> (Mat, Mat) {
        if !self.is_linearised(omega) {
            let (f, qc) = error_dynamics(&self.inertia, &self.inertia_inv, omega, h_b_nms, &self.noise);
            return discretize(&f, &qc, self.dt_s);
        }
        let (mut phi, mut qd) = if *h_b_nms == Vector3::zeros() { (self.phi0, self.qd0) } else { self.at_momentum(h_b_nms) };
        for i in 0..3 {
            phi += self.dphi[i] * omega[i];
            qd += self.dqd[i] * omega[i];
        }
        (phi, qd)
    }

    /// The exact Φ(0, h), Q_d(0, h), recomputed when h has moved.
    fn at_momentum(&mut self, h: &Vector3<f64>) -> (Mat, Mat) {
        if let Some((h0, phi, qd)) = &self.momentum {
            if (h - h0).norm() <= (1e-4 * h0.norm()).max(1e-9) {
                return (*phi, *qd);
            }
        }
        let (f, qc) = error_dynamics(&self.inertia, &self.inertia_inv, &Vector3::zeros(), h, &self.noise);
        let (phi, qd) = discretize(&f, &qc, self.dt_s);
        self.momentum = Some((*h, phi, qd));
        (phi, qd)
    }
}
