//! Low-precision analytic Sun position (Montenbruck & Gill, "Satellite
//! Orbits", §3.3.2), in the mean equator and equinox of J2000.
//!
//! Accuracy ≈ 0.1–1 arcmin and 0.1 % in distance — ample for solar
//! pressure, eclipses and the atmosphere's diurnal bulge.

use crate::constants::JD_J2000;
use nalgebra::Vector3;

/// Obliquity of the ecliptic at J2000, rad.
const OBLIQUITY_J2000_RAD: f64 = 23.439_291_11 * std::f64::consts::PI / 180.0;

/// Geocentric Sun position in ECI (J2000), m, at Julian date `jd` (TT ≈ UTC).
pub fn sun_position_eci_m(jd: f64) -> Vector3<f64> {
    let t = (jd - JD_J2000) / 36_525.0;
    let deg = std::f64::consts::PI / 180.0;
    let arcsec = deg / 3600.0;
    let m = (357.5256 + 35_999.049 * t) * deg;
    let lambda = 282.94 * deg + m + 6892.0 * arcsec * m.sin() + 72.0 * arcsec * (2.0 * m).sin();
    let r = (149.619 - 2.499 * m.cos() - 0.021 * (2.0 * m).cos()) * 1e9;
    let (sl, cl) = lambda.sin_cos();
    let (se, ce) = OBLIQUITY_J2000_RAD.sin_cos();
    Vector3::new(r * cl, r * sl * ce, r * sl * se)
}
