//! The running accumulators a run's statistics are made of: a root mean
//! square, a mean of the finite values, a measured window, the status
//! counts and the settling clock. Each takes one value per tick and keeps
//! nothing else.

use super::metrics::TickMetrics;

/// Root mean square, accumulated.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Rms {
    sum_sq: f64,
    n: u64,
}

impl Rms {
    /// Add a value.
    pub fn add(&mut self, x: f64) {
        self.sum_sq += x * x;
        self.n += 1;
    }

    /// √(Σx²/n); `empty` when nothing was added.
    pub fn value_or(&self, empty: f64) -> f64 {
        if self.n == 0 {
            empty
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }
}

/// Mean of the finite values added (NaN when there were none).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FiniteMean {
    sum: f64,
    n: u64,
}

impl FiniteMean {
    /// Add a value; non-finite values are skipped.
    pub fn add(&mut self, x: f64) {
        if x.is_finite() {
            self.sum += x;
            self.n += 1;
        }
    }

    /// The mean, NaN when empty.
    pub fn value(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            self.sum / self.n as f64
        }
    }
}

/// Pointing and knowledge over the ticks at t ≥ `from_ns`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// First simulated instant counted, ns.
    pub from_ns: u64,
    /// Ticks counted.
    pub ticks: u64,
    /// Line-of-sight error, rad.
    pub los_rad: Rms,
    /// Largest line-of-sight error, rad (NaN when empty).
    pub max_los_rad: f64,
    /// 3-axis attitude error norm, rad.
    pub attitude_3axis_rad: Rms,
    /// Line-of-sight knowledge error (the two cross-boresight axes), rad,
    /// over the ticks with an estimate of their own.
    pub los_knowledge_rad: Rms,
}

impl Window {
    /// A window from `from_s` of simulated time on.
    pub fn from_s(from_s: f64) -> Self {
        Self {
            from_ns: (from_s * 1e9).round() as u64,
            ticks: 0,
            los_rad: Rms::default(),
            max_los_rad: f64::NAN,
            attitude_3axis_rad: Rms::default(),
            los_knowledge_rad: Rms::default(),
        }
    }

    pub(super) fn add(&mut self, t_ns: u64, m: &TickMetrics) {
        if t_ns < self.from_ns {
            return;
        }
        self.ticks += 1;
        self.los_rad.add(m.los_err_rad);
        self.max_los_rad = self.max_los_rad.max(m.los_err_rad);
        self.attitude_3axis_rad.add(m.attitude_err_true_rad.norm());
        if m.has_estimate() {
            self.los_knowledge_rad.add(m.knowledge_err_rad.y.hypot(m.knowledge_err_rad.z));
        }
    }
}

/// Counts of what the controller and the estimator reported.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Commands from a QP solved to full accuracy.
    pub solved: u64,
    /// … to reduced accuracy.
    pub almost_solved: u64,
    /// QP failures that fell back to LQR.
    pub fallbacks: u64,
    /// Solves that reached their budget and fell back to LQR.
    pub late_solve_fallbacks: u64,
    /// Ticks the exact fast path answered (no QP solved).
    pub fast_path: u64,
    /// Ticks with no valid estimate yet.
    pub no_estimate: u64,
    /// Telescope samples the χ² gate rejected.
    pub telescope_rejected: u64,
    /// Star-tracker samples the gate rejected.
    pub star_tracker_rejected: u64,
    /// Telescope samples fused by the gate's lock-out recovery.
    pub telescope_recovered: u64,
    /// Star-tracker samples fused by the lock-out recovery.
    pub star_tracker_recovered: u64,
    /// Telescope samples that carried an injected outlier (truth).
    pub telescope_outliers: u64,
    /// Ticks whose estimate arrived after the scheduler stopped waiting (paced).
    pub estimate_late: u64,
    /// Ticks whose estimate never arrived (paced).
    pub estimate_never_arrived: u64,
}

/// When the line-of-sight error last came below a threshold to stay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settling {
    /// The threshold, rad.
    pub threshold_rad: f64,
    /// Since when (simulated ns) every tick has been below it; None while
    /// the latest tick is at or above it.
    pub below_since_ns: Option<u64>,
}

impl Settling {
    pub(super) fn add(&mut self, t_ns: u64, los_rad: f64) {
        // A NaN error is not "below": it unsettles like a large one.
        let below = los_rad < self.threshold_rad;
        if !below {
            self.below_since_ns = None;
        } else if self.below_since_ns.is_none() {
            self.below_since_ns = Some(t_ns);
        }
    }
}
