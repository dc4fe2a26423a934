//! Conical Earth-shadow model (Montenbruck & Gill §3.4.2): the fraction ν of
//! the solar disc visible from the spacecraft, 0 in umbra, 1 in sunlight.

use crate::constants::{R_EARTH_M, R_SUN_M};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Shadow factor ν ∈ [0, 1] for a spacecraft at `r_eci_m` with the Sun at
/// `r_sun_eci_m` (both geocentric).
pub fn shadow_factor(r_eci_m: &Vector3<f64>, r_sun_eci_m: &Vector3<f64>) -> f64 {
    let to_sun = r_sun_eci_m - r_eci_m;
    let d_sun = to_sun.norm();
    let d_earth = r_eci_m.norm();
    // Apparent radii of Sun (a) and Earth (b), and their separation (c).
    let a = (R_SUN_M / d_sun).asin();
    let b = (R_EARTH_M / d_earth).asin();
    let c = ((-r_eci_m).dot(&to_sun) / (d_earth * d_sun)).clamp(-1.0, 1.0).acos();
    if c >= a + b {
        1.0
    } else if c <= b - a {
        0.0
    } else if c <= a - b {
        // Annular: Earth's disc wholly inside the Sun's.
        1.0 - (b * b) / (a * a)
    } else {
        let x = (c * c + a * a - b * b) / (2.0 * c);
        let y = (a * a - x * x).max(0.0).sqrt();
        let area = a * a * (x / a).clamp(-1.0, 1.0).acos() + b * b * ((c - x) / b).clamp(-1.0, 1.0).acos() - c * y;
        (1.0 - area / (PI * a * a)).clamp(0.0, 1.0)
    }
}
