//! Star tracker: measured attitude q̃_bn = q_bn ⊗ δq(δθ), δθ Gaussian in the
//! tracker frame with σ across the boresight (default 10″) and about it
//! (default 60″), the boresight along body −z by default.

use crate::noise::normal3;
use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::frames::quat_from_rotation_vector;
use finepoint_plant::validate::{positive, ConfigError};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Star tracker configuration (TOML `[star_tracker]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StarTrackerConfig {
    /// 1σ noise about each axis across the boresight, arcsec.
    pub cross_sigma_arcsec: f64,
    /// 1σ noise about the boresight (roll), arcsec.
    pub roll_sigma_arcsec: f64,
    /// Boresight direction, body frame (normalised).
    pub boresight_b: [f64; 3],
}

impl Default for StarTrackerConfig {
    fn default() -> Self {
        Self { cross_sigma_arcsec: 10.0, roll_sigma_arcsec: 60.0, boresight_b: [0.0, 0.0, -1.0] }
    }
}

impl StarTrackerConfig {
    /// Reject non-positive noise and a zero boresight.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("cross_sigma_arcsec", self.cross_sigma_arcsec)?;
        positive("roll_sigma_arcsec", self.roll_sigma_arcsec)?;
        let b = Vector3::from(self.boresight_b);
        if !(b.iter().all(|v| v.is_finite()) && b.norm() > 1e-9) {
            return Err(ConfigError::new("boresight_b", format!("{:?}", self.boresight_b), "a finite non-zero vector"));
        }
        Ok(())
    }
}

/// A star tracker fixed in the body.
#[derive(Debug, Clone, PartialEq)]
pub struct StarTracker {
    /// Columns: tracker x, y (across) and z (boresight) axes in body components.
    axes_b: Matrix3<f64>,
    sigma_s_rad: Vector3<f64>,
}

impl StarTracker {
    /// A tracker from a validated configuration.
    pub fn new(cfg: &StarTrackerConfig) -> Result<Self, ConfigError> {
        cfg.validate().map_err(|e| e.under("star_tracker"))?;
        let z = Vector3::from(cfg.boresight_b).normalize();
        // Any axis across the boresight: cross with the body axis least aligned.
        let helper = if z.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let x = helper.cross(&z).normalize();
        let y = z.cross(&x);
        let c = cfg.cross_sigma_arcsec * ARCSEC_RAD;
        Ok(Self {
            axes_b: Matrix3::from_columns(&[x, y, z]),
            sigma_s_rad: Vector3::new(c, c, cfg.roll_sigma_arcsec * ARCSEC_RAD),
        })
    }

    /// The measurement noise covariance in body axes, rad².
    pub fn covariance_b(&self) -> Matrix3<f64> {
        let s2 = Matrix3::from_diagonal(&self.sigma_s_rad.component_mul(&self.sigma_s_rad));
        self.axes_b * s2 * self.axes_b.transpose()
    }

    /// One noisy attitude measurement of the true `q_bn`.
    pub fn sample<R: Rng + ?Sized>(&self, q_bn: &UnitQuaternion<f64>, rng: &mut R) -> UnitQuaternion<f64> {
        let dtheta_s = normal3(rng).component_mul(&self.sigma_s_rad);
        q_bn * quat_from_rotation_vector(&(self.axes_b * dtheta_s))
    }
}
