//! Per-trial dispersion of the mass properties: principal moments scaled by
//! (1 + p·N(0,1)), the principal frame rotated by a small random rotation of
//! σ = d per axis, and the centre of mass moved a fixed distance in a
//! uniformly random direction (PHYSICS.md: p = 10 %, d = 10°, 2 cm).

use super::config::is_physical_inertia;
use super::Spacecraft;
use crate::validate::{in_range, non_negative, ConfigError};
use nalgebra::{Matrix3, Rotation3, Vector3};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal, UnitSphere};
use serde::{Deserialize, Serialize};

/// Dispersion of inertia and centre of mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InertiaDispersion {
    /// 1σ relative scale of each principal moment (default 0.10).
    pub moment_sigma: f64,
    /// 1σ rotation of the principal frame per axis, degrees (default 10).
    pub axis_sigma_deg: f64,
    /// Distance of the centre of mass from the geometric centre, m (default 0.02).
    pub cg_offset_m: f64,
}

impl Default for InertiaDispersion {
    fn default() -> Self {
        Self { moment_sigma: 0.10, axis_sigma_deg: 10.0, cg_offset_m: 0.02 }
    }
}

impl InertiaDispersion {
    /// Reject negative or absurd spreads.
    pub fn validate(&self) -> Result<(), ConfigError> {
        in_range("moment_sigma", self.moment_sigma, 0.0, 0.5)?;
        in_range("axis_sigma_deg", self.axis_sigma_deg, 0.0, 90.0)?;
        non_negative("cg_offset_m", self.cg_offset_m)?;
        Ok(())
    }

    /// Draw a dispersed copy of `nominal` (its inertia taken as principal).
    /// Moment samples breaking the triangle inequality are redrawn.
    pub fn sample<R: Rng + ?Sized>(&self, nominal: &Spacecraft, rng: &mut R) -> Spacecraft {
        let d = nominal.inertia_b_kg_m2.diagonal();
        let moments = loop {
            let mut m = [0.0; 3];
            for (i, mi) in m.iter_mut().enumerate() {
                let n: f64 = StandardNormal.sample(rng);
                *mi = d[i] * (1.0 + self.moment_sigma * n);
            }
            if is_physical_inertia(m) {
                break m;
            }
        };
        let sigma_rad = self.axis_sigma_deg.to_radians();
        let mut axis = Vector3::zeros();
        for a in axis.iter_mut() {
            let n: f64 = StandardNormal.sample(rng);
            *a = sigma_rad * n;
        }
        let rot = Rotation3::from_scaled_axis(axis);
        let principal = Matrix3::from_diagonal(&Vector3::from(moments));
        let inertia = rot.matrix() * principal * rot.matrix().transpose();
        let dir: [f64; 3] = UnitSphere.sample(rng);
        let mut sc = nominal.clone();
        sc.inertia_b_kg_m2 = 0.5 * (inertia + inertia.transpose());
        sc.cg_offset_b_m = nominal.cg_offset_b_m + self.cg_offset_m * Vector3::from(dir);
        sc
    }
}
