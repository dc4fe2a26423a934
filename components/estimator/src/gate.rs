//! χ² innovation gating: the thresholds, and what the gate rejected.
//!
//! A measurement with k residuals r is fused only when its Mahalanobis
//! distance d² = rᵀ S⁻¹ r, S = H P Hᵀ + R, is at most the χ² quantile with
//! k degrees of freedom at the configured probability p: for a consistent
//! filter a good sample is then rejected with probability 1 − p, and an
//! outlier many σ away is (nearly) always rejected. The star tracker (k = 3)
//! and the telescope (k = 2) are gated; the gyro is not (its rate
//! measurement is what carries the filter between attitude samples, and a
//! gyro fault shows in the attitude sensors' innovations instead).
//!
//! The thresholds are computed once, when the filter is built; a probability
//! of 1 gives +∞ (never reject).
//!
//! A gate only protects a consistent filter: one whose covariance is far
//! too small (a wrong bias or noise model) will reject good samples too, and
//! then stays blind to them. The rejection counts are the symptom to watch.

use statrs::distribution::{ChiSquared, ContinuousCDF};

/// The d² above which `dof` residuals are rejected at gate `probability`:
/// the χ² quantile F⁻¹(probability; dof), or +∞ for probability 1.
/// `None` when `dof` is 0 or `probability` is outside (0, 1].
///
/// ```
/// use finepoint_estimator::chi_square_threshold;
/// // Two degrees of freedom have the closed form −2 ln(1 − p).
/// let t = chi_square_threshold(2, 0.999).unwrap();
/// assert!((t - (-2.0 * 0.001f64.ln())).abs() < 1e-9 * t);
/// assert_eq!(chi_square_threshold(3, 1.0), Some(f64::INFINITY));
/// assert_eq!(chi_square_threshold(2, 0.0), None);
/// ```
pub fn chi_square_threshold(dof: u32, probability: f64) -> Option<f64> {
    if dof == 0 || !(probability > 0.0 && probability <= 1.0) {
        return None;
    }
    if probability == 1.0 {
        return Some(f64::INFINITY);
    }
    let chi2 = ChiSquared::new(f64::from(dof)).ok()?;
    Some(chi2.inverse_cdf(probability))
}

/// The d² thresholds the filter gates with (`MekfConfig`'s probabilities
/// turned into χ² quantiles once, at construction); +∞ never rejects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GateThresholds {
    /// Star tracker, 3 degrees of freedom.
    pub star_tracker_d2: f64,
    /// Telescope, 2 degrees of freedom.
    pub telescope_d2: f64,
}

/// How many measurements the χ² gate has rejected since the filter was
/// built, per gated sensor (the gyro is never gated).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Rejections {
    /// Telescope samples rejected.
    pub telescope: u64,
    /// Star-tracker samples rejected.
    pub star_tracker: u64,
    /// Samples fused despite failing the gate, by the lock-out recovery
    /// (`gate_recovery_after`); these are not counted as rejected.
    pub recovered: u64,
    /// Samples that failed the gate but passed it under the disturbance-jump
    /// hypothesis (`disturbance_jump_nm`) and were fused with that jump's
    /// covariance added; these are not counted as rejected.
    pub jumps: u64,
    /// Windows of telescope innovations whose χ² sum showed the smooth
    /// torque model drifting (module `drift`); each added the jump
    /// hypothesis's covariance.
    pub drifts: u64,
}

/// Which measurements the χ² gate rejected in the last filter step. A
/// sensor that gave no sample (or an invalid one) in that step is `false`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RejectedFlags {
    /// The telescope sample was rejected.
    pub telescope: bool,
    /// The star-tracker sample was rejected.
    pub star_tracker: bool,
    /// The telescope sample failed the gate but the lock-out recovery fused it.
    pub telescope_recovered: bool,
    /// The star-tracker sample failed the gate but the lock-out recovery fused it.
    pub star_tracker_recovered: bool,
}
