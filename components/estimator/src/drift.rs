//! Slow-drift detection: the telescope's innovations over a window.
//!
//! The disturbance-jump hypothesis (module `jump`) is tried when one sample
//! fails its χ² gate. A change of the torque's *rate* — a penumbra's solar
//! torque ramping in, a low perigee's drag changing slope — fails no single
//! gate at first: the line of sight leaves the prediction quadratically, a
//! little more each tick, while the filter, confident in its smooth torque
//! model, follows too slowly, and by the time a sample fails its gate the
//! change is many periods old and the knowledge several σ off. Measured on
//! pointing-vs-sensing (seed 1, trial 63, 0.34″ sensing, a 360 km perigee):
//! the true torque rate turned by 6.4e-10 N·m/s within a tick, NEES went
//! from 8 to 1411, and 16 ticks later the gate began to reject while the
//! line of sight ran 4″ off (0.83″ RMS over the run).
//!
//! A consistent filter's normalised innovations d² are χ²-distributed, so
//! their sum over W samples is χ² with 2W degrees of freedom (two angles
//! per sample). When the sum exceeds its quantile at the telescope's gate
//! probability, the smooth model has drifted (each sample counts at most
//! the sample gate's threshold, so one outlier does not trip it: with 2 %
//! of 30″ outliers on paper-demo the uncapped sum made RMS pointing 0.41″
//! instead of 0.31″): the jump hypothesis's
//! covariance is added (the torque and its rate may have moved by up to
//! `disturbance_jump_nm`, `…/disturbance_jump_ramp_s`), and the window
//! starts again. This is the windowed-NIS test of manoeuvre detection in
//! target tracking (Bar-Shalom, Li & Kirubarajan, "Estimation with
//! Applications to Tracking and Navigation", §11.2).

use crate::model::N;
use crate::update::Row;
use nalgebra::{SMatrix, Vector3};

/// The last `len` telescope d² and their sum.
#[derive(Debug, Clone, PartialEq)]
pub struct DriftWindow {
    d2: [f64; MAX_WINDOW],
    len: usize,
    next: usize,
    filled: usize,
    threshold: f64,
}

/// The largest window, samples.
pub const MAX_WINDOW: usize = 100;

impl DriftWindow {
    /// A window of `len` samples (0: off) tripping above `threshold`.
    pub fn new(len: usize, threshold: f64) -> Self {
        Self { d2: [0.0; MAX_WINDOW], len: len.min(MAX_WINDOW), next: 0, filled: 0, threshold }
    }

    /// Forget the samples so far.
    pub fn clear(&mut self) {
        self.filled = 0;
        self.next = 0;
    }

    /// Add one sample's d²; true when the window is full and its sum
    /// exceeds the threshold (the window is then cleared).
    pub fn push(&mut self, d2: f64) -> bool {
        if self.len == 0 {
            return false;
        }
        self.d2[self.next] = d2;
        self.next = (self.next + 1) % self.len;
        self.filled = (self.filled + 1).min(self.len);
        let tripped = self.filled == self.len && self.d2[..self.len].iter().sum::<f64>() > self.threshold;
        if tripped {
            self.clear();
        }
        tripped
    }
}

/// The innovation's Mahalanobis distance νᵀ(H P Hᵀ + R)⁻¹ν of `row` with
/// the correction `dx` so far (`None` when singular).
pub fn innovation_d2(p: &SMatrix<f64, N, N>, dx: &SMatrix<f64, N, 1>, row: &Row) -> Option<f64> {
    let h = SMatrix::<f64, 3, N>::from_fn(|i, j| row.h[i][j]);
    let nu = Vector3::from_fn(|i, _| row.residual[i]) - h * dx;
    let s = h * p * h.transpose() + row.r;
    s.cholesky().map(|c| nu.dot(&c.solve(&nu)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trips_only_on_a_full_window_above_the_threshold() {
        let mut w = DriftWindow::new(3, 10.0);
        assert!(!w.push(4.0) && !w.push(4.0));
        // Full: 4 + 4 + 4 = 12 > 10.
        assert!(w.push(4.0));
        // Cleared: needs three more.
        assert!(!w.push(5.0) && !w.push(1.0) && !w.push(1.0));
        // Sliding: 1 + 1 + 9 = 11 > 10.
        assert!(w.push(9.0));
        let mut off = DriftWindow::new(0, 0.0);
        assert!(!off.push(1e9));
    }
}
