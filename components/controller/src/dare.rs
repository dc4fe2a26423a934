//! The discrete algebraic Riccati equation P = Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA,
//! solved by the structure-preserving doubling algorithm (quadratic
//! convergence; Chu, Fan & Lin 2005).

use nalgebra::DMatrix;

/// Why the DARE could not be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DareError {
    /// A matrix that must be inverted was singular.
    #[error("singular matrix in the doubling iteration (is R positive definite?)")]
    Singular,
    /// The iteration did not converge (is (A, B) stabilisable?).
    #[error("doubling iteration did not converge in {0} steps")]
    NoConvergence(usize),
}

/// The stabilising solution P of the DARE for (A, B, Q, R).
pub fn solve_dare(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<DMatrix<f64>, DareError> {
    let n = a.nrows();
    let r_inv = r.clone().try_inverse().ok_or(DareError::Singular)?;
    let mut ak = a.clone();
    let mut gk = b * r_inv * b.transpose();
    let mut hk = q.clone();
    let eye = DMatrix::<f64>::identity(n, n);
    for it in 0..100 {
        let w = (&eye + &gk * &hk).try_inverse().ok_or(DareError::Singular)?;
        let a_next = &ak * &w * &ak;
        let g_next = &gk + &ak * &w * &gk * ak.transpose();
        let h_next = &hk + ak.transpose() * &hk * &w * &ak;
        let change = (&h_next - &hk).norm() / h_next.norm().max(f64::MIN_POSITIVE);
        ak = a_next;
        gk = 0.5 * (&g_next + g_next.transpose());
        hk = 0.5 * (&h_next + h_next.transpose());
        if change < 1e-15 && it > 0 {
            return Ok(hk);
        }
    }
    Err(DareError::NoConvergence(100))
}
