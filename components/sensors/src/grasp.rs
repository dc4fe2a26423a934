//! All-starlight sensing (the study's "grasp" figure): the flux of every star
//! in the field down to a limiting magnitude, from the galactic-pole star
//! density of Bahcall & Soneira, centroided together. Grasp (étendue) is
//! aperture area × field solid angle. The photon-limited error uses the
//! total photon count; the detector term charges N_pix pixels per star.

use crate::budget::{CentroidError, SensingBudget};
use finepoint_plant::validate::{in_range, positive, ConfigError};
use serde::Serialize;
use std::f64::consts::PI;

/// Galactic-pole star density: (m_V, stars per magnitude per deg²).
pub const STAR_DENSITY: [(f64, f64); 8] = [
    (4.0861, 0.010818),
    (5.0402, 0.028644),
    (6.3380, 0.089950),
    (7.2035, 0.19734),
    (9.0192, 0.91779),
    (10.6627, 3.8530),
    (12.6498, 19.184),
    (14.8891, 80.467),
];

/// Stars per magnitude per deg² at `mag_v`, linear between table points
/// (zero outside the table).
pub fn star_density_per_mag_deg2(mag_v: f64) -> f64 {
    let t = &STAR_DENSITY;
    if mag_v < t[0].0 || mag_v > t[t.len() - 1].0 {
        return 0.0;
    }
    let i = t.iter().rposition(|p| p.0 <= mag_v).unwrap_or(0).min(t.len() - 2);
    let (m0, d0) = t[i];
    let (m1, d1) = t[i + 1];
    d0 + (d1 - d0) * (mag_v - m0) / (m1 - m0)
}

/// ∫ f(m) dm from the table's brightest magnitude to `limit_mag`, composite
/// Simpson on each linear segment (exact for the density; the flux weight
/// 10^(−0.4m) is smooth).
fn integrate_density(limit_mag: f64, weight: impl Fn(f64) -> f64) -> f64 {
    let mut total = 0.0;
    for w in STAR_DENSITY.windows(2) {
        let (a, b) = (w[0].0, w[1].0.min(limit_mag));
        if b <= a {
            break;
        }
        let n = 64;
        let h = (b - a) / n as f64;
        let f = |m: f64| star_density_per_mag_deg2(m) * weight(m);
        let mut s = f(a) + f(b);
        for k in 1..n {
            s += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        total += s * h / 3.0;
    }
    total
}

/// Solid angle of a cone of half-angle `half_angle_deg`, deg².
pub fn field_solid_angle_deg2(half_angle_deg: f64) -> f64 {
    let sr = 2.0 * PI * (1.0 - half_angle_deg.to_radians().cos());
    sr * (180.0 / PI).powi(2)
}

/// All-starlight sensing of one configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GraspPoint {
    /// Aperture diameter, mm.
    pub aperture_mm: f64,
    /// Field half-angle, degrees.
    pub fov_half_angle_deg: f64,
    /// Grasp = aperture area × field solid angle, cm²·deg².
    pub grasp_cm2_deg2: f64,
    /// Expected number of stars in the field.
    pub stars: f64,
    /// Photon-noise-only centroid error.
    pub photon_only: CentroidError,
    /// With the detector noise of every star's pixels.
    pub with_detector: CentroidError,
}

impl SensingBudget {
    /// Centroid error using every star in a field of half-angle
    /// `fov_half_angle_deg` down to `limit_mag`, sampled at `rate_hz`.
    pub fn all_starlight(
        &self,
        aperture_mm: f64,
        fov_half_angle_deg: f64,
        limit_mag: f64,
        rate_hz: f64,
    ) -> Result<GraspPoint, ConfigError> {
        positive("aperture_mm", aperture_mm)?;
        in_range("fov_half_angle_deg", fov_half_angle_deg, 1e-6, 90.0)?;
        in_range("limit_mag", limit_mag, STAR_DENSITY[0].0, STAR_DENSITY[STAR_DENSITY.len() - 1].0)?;
        positive("rate_hz", rate_hz)?;
        let t = 1.0 / rate_hz;
        let omega_deg2 = field_solid_angle_deg2(fov_half_angle_deg);
        let stars = omega_deg2 * integrate_density(limit_mag, |_| 1.0);
        // Flux-weighted: the field's light as a magnitude-0 equivalent count.
        let flux_mag0 = omega_deg2 * integrate_density(limit_mag, |m| 10f64.powf(-0.4 * m));
        let signal = self.signal_e(aperture_mm, 0.0, t) * flux_mag0;
        Ok(GraspPoint {
            aperture_mm,
            fov_half_angle_deg,
            grasp_cm2_deg2: SensingBudget::aperture_area_cm2(aperture_mm) * omega_deg2,
            stars,
            photon_only: self.centroid(aperture_mm, signal, 0.0),
            with_detector: self.centroid(aperture_mm, signal, self.detector_variance_e2(self.pixels_per_star * stars, t)),
        })
    }
}
