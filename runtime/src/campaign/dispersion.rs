//! The campaign file's dispersions: the true orbit and epoch
//! (`[orbit]`), mass properties (`[spacecraft]`), initial error
//! (`[initial]`) and the flight-model mismatch knobs (`[flight_model]`).

use super::kind::Kind;
use finepoint_plant::orbit::OrbitDispersion;
use finepoint_plant::spacecraft::InertiaDispersion;
use finepoint_plant::time::Epoch;
use finepoint_plant::validate::{in_range, ConfigError};
use serde::{Deserialize, Serialize};

/// Orbit and epoch ranges (PHYSICS.md: 400–600 km, e ≤ 0.03, perigee > 350 km, 2014–2017).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OrbitDispersionConfig {
    /// Lowest semi-major-axis altitude, km.
    pub altitude_min_km: f64,
    /// Highest semi-major-axis altitude, km.
    pub altitude_max_km: f64,
    /// Largest eccentricity.
    pub eccentricity_max: f64,
    /// Lowest perigee altitude, km (draws below are redrawn).
    pub perigee_min_km: f64,
    /// First epoch, UTC `YYYY-MM-DDTHH:MM:SSZ`.
    pub epoch_first: String,
    /// Last epoch, UTC.
    pub epoch_last: String,
}

impl Default for OrbitDispersionConfig {
    /// The plant's [`OrbitDispersion`] defaults, in config units.
    fn default() -> Self {
        let d = OrbitDispersion::default();
        Self {
            altitude_min_km: d.altitude_min_km,
            altitude_max_km: d.altitude_max_km,
            eccentricity_max: d.eccentricity_max,
            perigee_min_km: d.perigee_min_km,
            epoch_first: super::epoch_string(d.epoch_start_jd),
            epoch_last: super::epoch_string(d.epoch_end_jd),
        }
    }
}

/// Mass-property ranges (PHYSICS.md: 10 %, 10°, 2 cm).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpacecraftDispersionConfig {
    /// 1σ scale of each principal moment, %.
    pub moment_sigma_pct: f64,
    /// 1σ rotation of the principal frame per axis, degrees.
    pub axis_sigma_deg: f64,
    /// Distance of the centre of mass from the geometric centre, m (random direction).
    pub cg_offset_m: f64,
}

impl Default for SpacecraftDispersionConfig {
    /// The plant's [`InertiaDispersion`] defaults, in config units.
    fn default() -> Self {
        let d = InertiaDispersion::default();
        Self { moment_sigma_pct: d.moment_sigma * 100.0, axis_sigma_deg: d.axis_sigma_deg, cg_offset_m: d.cg_offset_m }
    }
}

/// Initial error: each axis N(0, σ).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct InitialDispersionConfig {
    /// 1σ initial attitude error per axis, arcsec.
    pub attitude_sigma_arcsec: f64,
    /// 1σ initial body rate per axis, arcsec/s.
    pub rate_sigma_arcsec_s: f64,
}

/// Flight-model mismatch knobs (`[flight_model]` of the scenario), each
/// drawn from the trial's seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct FlightMismatchConfig {
    /// 1σ error of each believed principal moment, %.
    pub inertia_error_pct: Option<f64>,
    /// 1σ rotation of the believed principal frame, degrees.
    pub inertia_error_deg: Option<f64>,
    /// Star tracker mounting error unknown to the filter, arcsec.
    pub star_tracker_misalignment_arcsec: Option<f64>,
    /// Telescope mounting error unknown to the filter, arcsec.
    pub telescope_misalignment_arcsec: Option<f64>,
}

impl FlightMismatchConfig {
    /// The knobs that are set, as (key under `[flight_model]`, value).
    pub fn set_knobs(&self) -> impl Iterator<Item = (&'static str, f64)> {
        [
            ("inertia_error_pct", self.inertia_error_pct),
            ("inertia_error_deg", self.inertia_error_deg),
            ("star_tracker_misalignment_arcsec", self.star_tracker_misalignment_arcsec),
            ("telescope_misalignment_arcsec", self.telescope_misalignment_arcsec),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| (k, v)))
    }
}

impl OrbitDispersionConfig {
    /// The sampler (epochs parsed).
    pub fn dispersion(&self) -> Result<OrbitDispersion, ConfigError> {
        let jd = |key: &str, s: &str| {
            Epoch::parse(s).map(|e| e.jd_utc()).map_err(|e| ConfigError::new(key, format!("\"{s}\""), e.to_string()))
        };
        let d = OrbitDispersion {
            altitude_min_km: self.altitude_min_km,
            altitude_max_km: self.altitude_max_km,
            eccentricity_max: self.eccentricity_max,
            perigee_min_km: self.perigee_min_km,
            epoch_start_jd: jd("epoch_first", &self.epoch_first)?,
            epoch_end_jd: jd("epoch_last", &self.epoch_last)?,
        };
        d.validate().map_err(|e| match e.key.as_str() {
            "epoch_start_jd" => ConfigError { key: "epoch_first".into(), ..e },
            "epoch_end_jd" => ConfigError { key: "epoch_last".into(), ..e },
            _ => e,
        })?;
        // A perigee floor that only e = 0 at the top altitude meets would
        // make the sampler redraw forever.
        if self.altitude_max_km - self.perigee_min_km < 1.0 && self.eccentricity_max > 0.0 {
            return Err(ConfigError::new("perigee_min_km", self.perigee_min_km, "at least 1 km below altitude_max_km"));
        }
        Ok(d)
    }
}

impl SpacecraftDispersionConfig {
    /// The sampler. A closed-loop campaign keeps the moments within 30 %
    /// (1σ); the spectrum campaign allows the plant's 50 %.
    pub fn dispersion(&self, kind: Kind) -> Result<InertiaDispersion, ConfigError> {
        let max_pct = if kind == Kind::Spectrum { 50.0 } else { 30.0 };
        in_range("moment_sigma_pct", self.moment_sigma_pct, 0.0, max_pct)?;
        let d = InertiaDispersion {
            moment_sigma: self.moment_sigma_pct / 100.0,
            axis_sigma_deg: self.axis_sigma_deg,
            cg_offset_m: self.cg_offset_m,
        };
        d.validate()?;
        Ok(d)
    }
}
