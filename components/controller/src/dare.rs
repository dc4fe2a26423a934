//! The discrete algebraic Riccati equation P = Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA,
//! solved by the structure-preserving doubling algorithm (quadratic
//! convergence; Chu, Fan & Lin 2005). Statically sized, so every product is
//! nalgebra's own loop: bit-identical on every x86-64 CPU (dynamically sized
//! products above 5×5 go to a kernel chosen by CPU features at run time).

use nalgebra::SMatrix;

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
pub fn solve_dare<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
) -> Result<SMatrix<f64, N, N>, DareError> {
    let r_inv = r.try_inverse().ok_or(DareError::Singular)?;
    let mut ak = *a;
    let mut gk = b * r_inv * b.transpose();
    let mut hk = *q;
    let eye = SMatrix::<f64, N, N>::identity();
    for it in 0..100 {
        let w = (eye + gk * hk).try_inverse().ok_or(DareError::Singular)?;
        let a_next = ak * w * ak;
        let g_next = gk + ak * w * gk * ak.transpose();
        let h_next = hk + ak.transpose() * hk * w * ak;
        let change = (h_next - hk).norm() / h_next.norm().max(f64::MIN_POSITIVE);
        ak = a_next;
        gk = 0.5 * (g_next + g_next.transpose());
        hk = 0.5 * (h_next + h_next.transpose());
        if change < 1e-15 && it > 0 {
            return Ok(hk);
        }
    }
    Err(DareError::NoConvergence(100))
}
