//! Measurement models (residual, Jacobian, noise) and the Joseph-form update.

use crate::filter::StateEstimate;
use crate::model::N;
use finepoint_plant::frames::attitude_error_rad;
use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, UnitQuaternion, Vector3};

/// One measurement's rows of the stacked update.
#[derive(Debug, Clone)]
pub struct Row {
    /// z − h(x̂).
    pub residual: DVector<f64>,
    /// ∂h/∂δx.
    pub h: DMatrix<f64>,
    /// Noise covariance.
    pub r: DMatrix<f64>,
}

impl Row {
    /// Gyro: ω̃ = ω + b + v.
    pub fn gyro(x: &StateEstimate, w: &Vector3<f64>, var: f64) -> Self {
        let res = w - (x.omega_b_rad_s + x.gyro_bias_rad_s);
        let mut h = DMatrix::zeros(3, N);
        for i in 0..3 {
            h[(i, 3 + i)] = 1.0;
            h[(i, 6 + i)] = 1.0;
        }
        Self { residual: DVector::from_column_slice(res.as_slice()), h, r: DMatrix::identity(3, 3) * var }
    }

    /// Star tracker: q̃ = q ⊗ δq(v); residual is the rotation vector of q̂* ⊗ q̃.
    pub fn star_tracker(x: &StateEstimate, q: &UnitQuaternion<f64>, cov_b: &Matrix3<f64>) -> Self {
        let res = attitude_error_rad(&x.q_bn, q);
        let mut h = DMatrix::zeros(3, N);
        for i in 0..3 {
            h[(i, i)] = 1.0;
        }
        let r = DMatrix::from_iterator(3, 3, cov_b.iter().copied());
        Self { residual: DVector::from_column_slice(res.as_slice()), h, r }
    }

    /// Telescope: the two line-of-sight angles of the guide star.
    /// With q = q̂ ⊗ δq(δθ), s_b ≈ ŝ_b + [ŝ_b×] δθ.
    pub fn telescope(x: &StateEstimate, star_n: &Vector3<f64>, los: [f64; 2], sigma_rad: f64) -> Self {
        let s = x.q_bn.inverse_transform_vector(star_n);
        let pred = [s.y.atan2(s.x), s.z.atan2(s.x)];
        let dxy = s.x * s.x + s.y * s.y;
        let dxz = s.x * s.x + s.z * s.z;
        let d_los = SMatrix::<f64, 2, 3>::new(-s.y / dxy, s.x / dxy, 0.0, -s.z / dxz, 0.0, s.x / dxz);
        let h_theta = d_los * s.cross_matrix();
        let mut h = DMatrix::zeros(2, N);
        for i in 0..2 {
            for j in 0..3 {
                h[(i, j)] = h_theta[(i, j)];
            }
        }
        Self {
            residual: DVector::from_vec(vec![los[0] - pred[0], los[1] - pred[1]]),
            h,
            r: DMatrix::identity(2, 2) * sigma_rad * sigma_rad,
        }
    }
}

/// Fuse the stacked rows into `p` (Joseph form); returns the error-state
/// correction, or `None` when the innovation covariance is singular.
pub fn measurement_update(p: &mut SMatrix<f64, N, N>, rows: &[Row]) -> Option<SMatrix<f64, N, 1>> {
    let m: usize = rows.iter().map(|r| r.residual.len()).sum();
    let mut z = DVector::zeros(m);
    let mut h = DMatrix::zeros(m, N);
    let mut r = DMatrix::zeros(m, m);
    let mut o = 0;
    for row in rows {
        let k = row.residual.len();
        z.rows_mut(o, k).copy_from(&row.residual);
        h.rows_mut(o, k).copy_from(&row.h);
        r.view_mut((o, o), (k, k)).copy_from(&row.r);
        o += k;
    }
    let pd = DMatrix::from_iterator(N, N, p.iter().copied());
    let s = &h * &pd * h.transpose() + &r;
    let chol = s.cholesky()?;
    // K = P Hᵀ S⁻¹  ⇔  S Kᵀ = H P.
    let k = chol.solve(&(&h * &pd)).transpose();
    let dx = &k * z;
    let ikh = DMatrix::identity(N, N) - &k * &h;
    let pn = &ikh * &pd * ikh.transpose() + &k * r * k.transpose();
    for i in 0..N {
        for j in 0..N {
            p[(i, j)] = 0.5 * (pn[(i, j)] + pn[(j, i)]);
        }
    }
    Some(SMatrix::<f64, N, 1>::from_iterator(dx.iter().copied()))
}
