//! Where the spacecraft is and where it points: the orbit (TOML `[orbit]`),
//! the target (`[target]`) and the initial error relative to it
//! (`[initial]`).

use finepoint_plant::orbit::KeplerElements;
use finepoint_plant::validate::ConfigError;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Orbit elements in config units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitConfig {
    /// Semi-major axis, km.
    pub semi_major_axis_km: f64,
    /// Eccentricity.
    #[serde(default)]
    pub eccentricity: f64,
    /// Inclination, degrees.
    pub inclination_deg: f64,
    /// RAAN, degrees.
    #[serde(default)]
    pub raan_deg: f64,
    /// Argument of perigee, degrees.
    #[serde(default)]
    pub arg_perigee_deg: f64,
    /// Mean anomaly at the epoch, degrees.
    #[serde(default)]
    pub mean_anomaly_deg: f64,
}

impl OrbitConfig {
    /// The elements in SI units.
    pub fn elements(&self) -> KeplerElements {
        KeplerElements {
            semi_major_axis_m: self.semi_major_axis_km * 1e3,
            eccentricity: self.eccentricity,
            inclination_rad: self.inclination_deg.to_radians(),
            raan_rad: self.raan_deg.to_radians(),
            arg_perigee_rad: self.arg_perigee_deg.to_radians(),
            mean_anomaly_rad: self.mean_anomaly_deg.to_radians(),
        }
    }
}

/// The target: the telescope boresight (+x) points at (RA, Dec); the guide
/// star is the target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TargetConfig {
    /// Right ascension, degrees.
    pub ra_deg: f64,
    /// Declination, degrees.
    pub dec_deg: f64,
    /// Roll about the boresight, degrees.
    pub roll_deg: f64,
}

impl Default for TargetConfig {
    fn default() -> Self {
        // Polaris, roughly: far from the ecliptic.
        Self { ra_deg: 37.95, dec_deg: 89.26, roll_deg: 0.0 }
    }
}

impl TargetConfig {
    /// Unit direction to the target, inertial frame.
    pub fn direction_n(&self) -> Vector3<f64> {
        let (ra, dec) = (self.ra_deg.to_radians(), self.dec_deg.to_radians());
        Vector3::new(dec.cos() * ra.cos(), dec.cos() * ra.sin(), dec.sin())
    }

    /// Target attitude q_rn: body +x on the target, rolled by `roll_deg`.
    pub fn attitude(&self) -> UnitQuaternion<f64> {
        let x = self.direction_n();
        let helper = if x.z.abs() < 0.99 { Vector3::z() } else { Vector3::x() };
        let y = helper.cross(&x).normalize();
        let z = x.cross(&y);
        let base = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z])));
        base * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), self.roll_deg.to_radians())
    }
}

/// Initial condition relative to the target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialConfig {
    /// Initial attitude error (rotation vector, body frame), arcsec per axis.
    pub attitude_error_arcsec: [f64; 3],
    /// Initial body rate, arcsec/s per axis.
    pub rate_arcsec_s: [f64; 3],
}

impl Default for InitialConfig {
    fn default() -> Self {
        Self { attitude_error_arcsec: [1.0; 3], rate_arcsec_s: [0.1; 3] }
    }
}

/// An orbit-elements error (SI keys) named by the key the file has.
pub(super) fn orbit_error(e: ConfigError, o: &OrbitConfig) -> ConfigError {
    if e.key != "semi_major_axis_m" {
        return e.under("orbit");
    }
    let a = o.semi_major_axis_km;
    let r_earth_km = finepoint_plant::constants::R_EARTH_M / 1e3;
    let hint = if a < r_earth_km {
        format!(
            "; {a} km is inside the Earth: if it is an altitude, write {:.1} (Earth radius {r_earth_km} km + {a} km)",
            r_earth_km + a
        )
    } else {
        String::new()
    };
    ConfigError::new("orbit.semi_major_axis_km", a, format!("{}{hint}", e.allowed))
}
