//! Acquisition: the line of sight taken from the telescope, as flight
//! software does on the first guide-star sample (and after a long loss),
//! instead of an update pulling a star-tracker-class estimate in.
//!
//! With the boresight along body +x the telescope's two angles see the
//! cross-boresight attitude errors a = (δθ_y, δθ_z) and, through the
//! exposure, the rate (H_ω = −T/2·H_θ) and a little roll. The reset
//! discards the prior knowledge of a and takes it from the sample alone: with
//! H = [H_a  L] split into the 2 × 2 block on a and the rest L (every other
//! state), G = H_a⁻¹ and the correction so far `dx`,
//!
//! a ← G (r − L·dx_rest),
//! Cov(a) = G (L P Lᵀ + R) Gᵀ,  Cov(a, rest) = −G L P_rest,
//!
//! the Kalman update's limit for an infinitely uncertain prior on a; the
//! other states' covariance is untouched. For an instantaneous sample of a
//! star on the boresight (L = 0) that is a = the measured angles with
//! covariance G R Gᵀ = σ²_tel·I, uncorrelated with the rest; for an
//! exposure-averaged sample a also carries the (T/2)² P_ω of not knowing
//! how far the star moved since the exposure's mean.

use crate::model::N;
use crate::update::Row;
use nalgebra::{Matrix2, SMatrix, Vector2};

/// Reset δθ_y, δθ_z in `dx` and their covariance in `p` to telescope
/// measurement `row` (a two-residual telescope row). `None` when the
/// Jacobian block is singular (the guide star at 90° from the boresight).
pub fn reset_line_of_sight(p: &mut SMatrix<f64, N, N>, dx: &mut SMatrix<f64, N, 1>, row: &Row) -> Option<()> {
    let h_a = Matrix2::new(row.h[0][1], row.h[0][2], row.h[1][1], row.h[1][2]);
    let g = h_a.try_inverse()?;
    let mut l = SMatrix::<f64, 2, N>::zeros();
    for i in 0..2 {
        l.set_row(i, &row.h[i]);
    }
    l.column_mut(1).fill(0.0);
    l.column_mut(2).fill(0.0);
    let a = g * (Vector2::new(row.residual[0], row.residual[1]) - l * *dx);
    dx[1] = a.x;
    dx[2] = a.y;
    let m = l * *p; // L P, which reads only the rest's rows of P.
    let r = row.r.fixed_view::<2, 2>(0, 0).into_owned();
    let cov_a = g * (m * l.transpose() + r) * g.transpose();
    let cross = -g * m; // Cov(a, ·); its a columns are replaced below.
    for k in 0..N {
        p[(1, k)] = cross[(0, k)];
        p[(2, k)] = cross[(1, k)];
        p[(k, 1)] = cross[(0, k)];
        p[(k, 2)] = cross[(1, k)];
    }
    p[(1, 1)] = cov_a[(0, 0)];
    p[(1, 2)] = 0.5 * (cov_a[(0, 1)] + cov_a[(1, 0)]);
    p[(2, 1)] = p[(1, 2)];
    p[(2, 2)] = cov_a[(1, 1)];
    Some(())
}
