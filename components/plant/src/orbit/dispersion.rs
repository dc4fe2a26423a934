//! The campaign dispersion of orbits and epochs (PHYSICS.md, the study's
//! text): altitude 400–600 km, eccentricity 0–0.03 with perigee above
//! 350 km, inclination, RAAN, argument of perigee and mean anomaly uniform,
//! epoch uniform in 2014-01-01 … 2017-12-31 UTC.

use super::KeplerElements;
use crate::constants::R_EARTH_M;
use crate::time::Epoch;
use crate::validate::{in_range, non_negative, positive, ConfigError};
use rand::Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// Ranges from which trial orbits and epochs are drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OrbitDispersion {
    /// Lowest altitude of the semi-major axis above R⊕, km.
    pub altitude_min_km: f64,
    /// Highest altitude of the semi-major axis above R⊕, km.
    pub altitude_max_km: f64,
    /// Largest eccentricity.
    pub eccentricity_max: f64,
    /// Lowest allowed perigee altitude, km (samples below are redrawn).
    pub perigee_min_km: f64,
    /// First epoch, Julian date UTC (default 2014-01-01T00:00Z).
    pub epoch_start_jd: f64,
    /// Last epoch, Julian date UTC (default 2017-12-31T00:00Z).
    pub epoch_end_jd: f64,
}

impl Default for OrbitDispersion {
    fn default() -> Self {
        Self {
            altitude_min_km: 400.0,
            altitude_max_km: 600.0,
            eccentricity_max: 0.03,
            perigee_min_km: 350.0,
            epoch_start_jd: 2_456_658.5, // 2014-01-01T00:00Z
            epoch_end_jd: 2_458_118.5,   // 2017-12-31T00:00Z
        }
    }
}

impl OrbitDispersion {
    /// Reject ranges that are empty, inverted or outside the atmosphere model.
    pub fn validate(&self) -> Result<(), ConfigError> {
        in_range("altitude_min_km", self.altitude_min_km, 150.0, 1000.0)?;
        in_range("altitude_max_km", self.altitude_max_km, self.altitude_min_km, 1000.0)?;
        in_range("eccentricity_max", self.eccentricity_max, 0.0, 0.2)?;
        non_negative("perigee_min_km", self.perigee_min_km)?;
        if self.perigee_min_km > self.altitude_max_km {
            return Err(ConfigError::new(
                "perigee_min_km",
                self.perigee_min_km,
                format!("at most altitude_max_km = {}", self.altitude_max_km),
            ));
        }
        positive("epoch_start_jd", self.epoch_start_jd)?;
        in_range("epoch_end_jd", self.epoch_end_jd, self.epoch_start_jd, 5_373_484.5)?;
        Ok(())
    }

    /// Draw one orbit and epoch.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> (KeplerElements, Epoch) {
        let (a_m, e) = loop {
            let alt_km = rng.random_range(self.altitude_min_km..=self.altitude_max_km);
            let e = rng.random_range(0.0..=self.eccentricity_max);
            let a_m = R_EARTH_M + alt_km * 1e3;
            if a_m * (1.0 - e) - R_EARTH_M >= self.perigee_min_km * 1e3 {
                break (a_m, e);
            }
        };
        let elements = KeplerElements {
            semi_major_axis_m: a_m,
            eccentricity: e,
            inclination_rad: rng.random_range(0.0..=PI),
            raan_rad: rng.random_range(0.0..TAU),
            arg_perigee_rad: rng.random_range(0.0..TAU),
            mean_anomaly_rad: rng.random_range(0.0..TAU),
        };
        let jd = rng.random_range(self.epoch_start_jd..=self.epoch_end_jd);
        (elements, Epoch::from_jd_utc(jd))
    }
}
