//! Keplerian elements and their conversion to an ECI state.

use super::OrbitState;
use crate::constants::{J2_EARTH, MU_EARTH_M3_S2, R_EARTH_M};
use crate::validate::{in_range, positive, ConfigError};
use nalgebra::{Rotation3, Vector3};
use std::f64::consts::TAU;

/// Classical osculating Keplerian elements (angles in radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerElements {
    /// Semi-major axis a, m.
    pub semi_major_axis_m: f64,
    /// Eccentricity e (0 ≤ e < 1).
    pub eccentricity: f64,
    /// Inclination i, rad.
    pub inclination_rad: f64,
    /// Right ascension of the ascending node Ω, rad.
    pub raan_rad: f64,
    /// Argument of perigee ω, rad.
    pub arg_perigee_rad: f64,
    /// Mean anomaly M at epoch, rad.
    pub mean_anomaly_rad: f64,
}

impl KeplerElements {
    /// A circular orbit of radius `a_m` and inclination `i_rad`, node and
    /// phase at zero.
    pub fn circular(a_m: f64, i_rad: f64) -> Self {
        Self {
            semi_major_axis_m: a_m,
            eccentricity: 0.0,
            inclination_rad: i_rad,
            raan_rad: 0.0,
            arg_perigee_rad: 0.0,
            mean_anomaly_rad: 0.0,
        }
    }

    /// Reject elements that are not a closed orbit above 100 km perigee altitude.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("semi_major_axis_m", self.semi_major_axis_m)?;
        in_range("eccentricity", self.eccentricity, 0.0, 0.99)?;
        in_range("inclination_deg", self.inclination_rad.to_degrees(), 0.0, 180.0)?;
        for (k, v) in
            [("raan_deg", self.raan_rad), ("arg_perigee_deg", self.arg_perigee_rad), ("mean_anomaly_deg", self.mean_anomaly_rad)]
        {
            in_range(k, v.to_degrees(), -360.0, 360.0)?;
        }
        let perigee_alt_km = (self.semi_major_axis_m * (1.0 - self.eccentricity) - R_EARTH_M) / 1e3;
        if perigee_alt_km < 100.0 {
            return Err(ConfigError::new(
                "semi_major_axis_m",
                self.semi_major_axis_m,
                format!("a perigee altitude of at least 100 km (this one is {perigee_alt_km:.1} km)"),
            ));
        }
        Ok(())
    }

    /// Two-body orbital period, s.
    pub fn period_s(&self) -> f64 {
        TAU * (self.semi_major_axis_m.powi(3) / MU_EARTH_M3_S2).sqrt()
    }

    /// Eccentric anomaly E from Kepler's equation M = E − e sin E (Newton).
    pub fn eccentric_anomaly_rad(&self) -> f64 {
        let e = self.eccentricity;
        let m = self.mean_anomaly_rad.rem_euclid(TAU);
        let mut ecc = if e < 0.8 { m } else { std::f64::consts::PI };
        for _ in 0..50 {
            let f = ecc - e * ecc.sin() - m;
            let step = f / (1.0 - e * ecc.cos());
            ecc -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        ecc
    }
}

impl OrbitState {
    /// The ECI position and velocity at the elements' epoch.
    pub fn from_elements(el: &KeplerElements) -> Self {
        let a = el.semi_major_axis_m;
        let e = el.eccentricity;
        let ecc = el.eccentric_anomaly_rad();
        let (sin_e, cos_e) = ecc.sin_cos();
        let root = (1.0 - e * e).sqrt();
        // Perifocal frame: x towards perigee, z along the angular momentum.
        let r_pf = Vector3::new(a * (cos_e - e), a * root * sin_e, 0.0);
        let edot = (MU_EARTH_M3_S2 / a.powi(3)).sqrt() / (1.0 - e * cos_e);
        let v_pf = Vector3::new(-a * sin_e * edot, a * root * cos_e * edot, 0.0);
        let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), el.raan_rad)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), el.inclination_rad)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), el.arg_perigee_rad);
        Self { r_eci_m: rot * r_pf, v_eci_m_s: rot * v_pf }
    }
}

/// Secular J2 regression rate of the ascending node (closed form):
/// Ω̇ = −(3/2) n J2 (R⊕/p)² cos i, rad/s.
pub fn j2_nodal_rate_rad_s(el: &KeplerElements) -> f64 {
    let a = el.semi_major_axis_m;
    let n = (MU_EARTH_M3_S2 / a.powi(3)).sqrt();
    let p = a * (1.0 - el.eccentricity * el.eccentricity);
    -1.5 * n * J2_EARTH * (R_EARTH_M / p).powi(2) * el.inclination_rad.cos()
}
