//! Measurement models (residual, Jacobian, noise) and the Joseph-form
//! update, processed one whitened scalar at a time: each measurement's
//! noise is decorrelated by its Cholesky factor, then every scalar row is
//! fused in turn. For a linearised model this equals the stacked update;
//! it keeps every product statically sized (nalgebra's own loops), so the
//! filter is bit-identical on every x86-64 CPU.

use crate::filter::StateEstimate;
use crate::model::N;
use finepoint_plant::frames::attitude_error_rad;
use nalgebra::{DMatrix, Matrix3, SMatrix, UnitQuaternion, Vector3};

/// One measurement: k scalar residuals, their Jacobian rows and noise covariance.
#[derive(Debug, Clone)]
pub struct Row {
    /// z − h(x̂), k entries.
    pub residual: Vec<f64>,
    /// ∂h/∂δx, one row per residual.
    pub h: Vec<SMatrix<f64, 1, N>>,
    /// Noise covariance (k × k).
    pub r: DMatrix<f64>,
}

fn unit_row(cols: &[usize]) -> SMatrix<f64, 1, N> {
    let mut h = SMatrix::<f64, 1, N>::zeros();
    for c in cols {
        h[*c] = 1.0;
    }
    h
}

impl Row {
    /// Gyro: ω̃ = ω + b + v.
    pub fn gyro(x: &StateEstimate, w: &Vector3<f64>, var: f64) -> Self {
        let res = w - (x.omega_b_rad_s + x.gyro_bias_rad_s);
        Self {
            residual: res.iter().copied().collect(),
            h: (0..3).map(|i| unit_row(&[3 + i, 6 + i])).collect(),
            r: DMatrix::identity(3, 3) * var,
        }
    }

    /// Star tracker: q̃ = q ⊗ δq(v); residual is the rotation vector of q̂* ⊗ q̃.
    pub fn star_tracker(x: &StateEstimate, q: &UnitQuaternion<f64>, cov_b: &Matrix3<f64>) -> Self {
        let res = attitude_error_rad(&x.q_bn, q);
        Self {
            residual: res.iter().copied().collect(),
            h: (0..3).map(|i| unit_row(&[i])).collect(),
            r: DMatrix::from_iterator(3, 3, cov_b.iter().copied()),
        }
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
        let h = (0..2)
            .map(|i| {
                let mut row = SMatrix::<f64, 1, N>::zeros();
                for j in 0..3 {
                    row[j] = h_theta[(i, j)];
                }
                row
            })
            .collect();
        Self { residual: vec![los[0] - pred[0], los[1] - pred[1]], h, r: DMatrix::identity(2, 2) * sigma_rad * sigma_rad }
    }
}

/// Fuse `rows` into `p` (Joseph form, one whitened scalar at a time);
/// returns the error-state correction, or `None` when a noise covariance
/// or an innovation variance is not positive.
pub fn measurement_update(p: &mut SMatrix<f64, N, N>, rows: &[Row]) -> Option<SMatrix<f64, N, 1>> {
    let mut dx = SMatrix::<f64, N, 1>::zeros();
    let eye = SMatrix::<f64, N, N>::identity();
    for row in rows {
        let k = row.residual.len();
        let l = row.r.clone().cholesky()?.l();
        // Whiten by forward substitution: z′ = L⁻¹ z, H′ = L⁻¹ H, R′ = I.
        let mut z = row.residual.clone();
        let mut h = row.h.clone();
        for i in 0..k {
            for j in 0..i {
                z[i] -= l[(i, j)] * z[j];
                let hj = h[j];
                h[i] -= hj * l[(i, j)];
            }
            z[i] /= l[(i, i)];
            h[i] /= l[(i, i)];
        }
        for i in 0..k {
            let ph = *p * h[i].transpose();
            let s = (h[i] * ph)[0] + 1.0;
            if !(s > 0.0 && s.is_finite()) {
                return None;
            }
            let gain = ph / s;
            let innovation = z[i] - (h[i] * dx)[0];
            dx += gain * innovation;
            let ikh = eye - gain * h[i];
            let pn = ikh * *p * ikh.transpose() + gain * gain.transpose();
            *p = 0.5 * (pn + pn.transpose());
        }
    }
    Some(dx)
}
