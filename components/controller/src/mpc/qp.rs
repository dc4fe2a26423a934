//! The MPC quadratic program in clarabel's form, min ½zᵀPz s.t. Az + s = b,
//! s ∈ {0}^{6N} × ℝ₊^{6N}, over scaled variables
//! z = [v′₀ … v′_{N−1}, x′₁ … x′_N], v = u + τ̂ the net torque (v = s_u v′) and
//! x = S x′ (S = diag(θ_ref, ω_ref)). Only b changes from tick to tick.

use crate::model::PointingModel;
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;
use nalgebra::{Matrix3, SMatrix, Vector3};

/// The fixed parts of the QP and what is needed to refill b.
#[derive(Debug, Clone)]
pub struct QpLayout {
    /// Horizon N.
    pub horizon: usize,
    /// Scaled state transition Ã = S⁻¹ A S.
    pub a_s: SMatrix<f64, 6, 6>,
    /// Torque scale s_u, N·m.
    pub s_u: f64,
    /// State scale S (diagonal).
    pub s_x: SMatrix<f64, 6, 1>,
    /// Quadratic cost (upper triangle).
    pub p: CscMatrix<f64>,
    /// Constraint matrix.
    pub a: CscMatrix<f64>,
    /// Cones.
    pub cones: Vec<SupportedConeT<f64>>,
}

fn push_block<const R: usize, const C: usize>(
    trip: &mut (Vec<usize>, Vec<usize>, Vec<f64>),
    row0: usize,
    col0: usize,
    m: &SMatrix<f64, R, C>,
    upper_only: bool,
) {
    for i in 0..R {
        for j in 0..C {
            // P and A never change after construction (only b is updated),
            // so exact zeros are left out: a sparser KKT system factors faster.
            if (upper_only && row0 + i > col0 + j) || m[(i, j)] == 0.0 {
                continue;
            }
            trip.0.push(row0 + i);
            trip.1.push(col0 + j);
            trip.2.push(m[(i, j)]);
        }
    }
}

impl QpLayout {
    /// Build P, A and the cones for horizon `n`, weights Q, R, terminal P_N.
    pub fn new(
        model: &PointingModel,
        n: usize,
        q: &SMatrix<f64, 6, 6>,
        r: &Matrix3<f64>,
        p_terminal: &SMatrix<f64, 6, 6>,
        s_u: f64,
        s_x: SMatrix<f64, 6, 1>,
    ) -> Self {
        let s = SMatrix::<f64, 6, 6>::from_diagonal(&s_x);
        let s_inv = SMatrix::<f64, 6, 6>::from_diagonal(&s_x.map(|v| 1.0 / v));
        let a_s = s_inv * model.a * s;
        let b_s = s_inv * model.b * s_u;
        let (nu, nx) = (3 * n, 6 * n);
        let nvar = nu + nx;
        let xcol = |k: usize| nu + 6 * (k - 1); // column of x′_k, k ≥ 1
                                                // Cost.
        let mut pt = (Vec::new(), Vec::new(), Vec::new());
        let r_s: SMatrix<f64, 3, 3> = r * (s_u * s_u);
        let q_s = s * q * s;
        let pn_s = s * p_terminal * s;
        for k in 0..n {
            push_block(&mut pt, 3 * k, 3 * k, &r_s, true);
        }
        for k in 1..=n {
            let w = if k == n { &pn_s } else { &q_s };
            push_block(&mut pt, xcol(k), xcol(k), w, true);
        }
        let p = CscMatrix::new_from_triplets(nvar, nvar, pt.0, pt.1, pt.2);
        // Constraints: dynamics (6N equalities) then the torque box (6N).
        let mut at = (Vec::new(), Vec::new(), Vec::new());
        let eye6 = SMatrix::<f64, 6, 6>::identity();
        for k in 0..n {
            let row = 6 * k;
            push_block(&mut at, row, xcol(k + 1), &eye6, false);
            push_block(&mut at, row, 3 * k, &(-b_s), false);
            if k >= 1 {
                push_block(&mut at, row, xcol(k), &(-a_s), false);
            }
        }
        let eye3 = SMatrix::<f64, 3, 3>::identity();
        for k in 0..n {
            push_block(&mut at, nx + 6 * k, 3 * k, &eye3, false);
            push_block(&mut at, nx + 6 * k + 3, 3 * k, &(-eye3), false);
        }
        let a = CscMatrix::new_from_triplets(2 * nx, nvar, at.0, at.1, at.2);
        let cones = vec![SupportedConeT::ZeroConeT(nx), SupportedConeT::NonnegativeConeT(nx)];
        Self { horizon: n, a_s, s_u, s_x, p, a, cones }
    }

    /// Fill b for initial state `x0` (unscaled) and the disturbance on each
    /// horizon step, with per-axis limit `limit_nm`.
    pub fn fill_b(&self, b: &mut [f64], x0: &SMatrix<f64, 6, 1>, disturbance: impl Fn(usize) -> Vector3<f64>, limit_nm: f64) {
        let n = self.horizon;
        let nx = 6 * n;
        b.iter_mut().for_each(|v| *v = 0.0);
        let x0_s = x0.component_div(&self.s_x);
        let first = self.a_s * x0_s;
        b[..6].copy_from_slice(first.as_slice());
        for k in 0..n {
            let d = disturbance(k);
            for i in 0..3 {
                // u = v − d and −limit ≤ u ≤ limit, in units of s_u.
                b[nx + 6 * k + i] = (limit_nm + d[i]) / self.s_u;
                b[nx + 6 * k + 3 + i] = (limit_nm - d[i]) / self.s_u;
            }
        }
    }
}
