//! Gravity-gradient torque τ = 3μ/|r|³ · n̂ × (J n̂).

use crate::constants::MU_EARTH_M3_S2;
use nalgebra::{Matrix3, Vector3};

/// Gravity-gradient torque, body frame, N·m. `zenith_b` is the local
/// zenith — the unit vector from Earth's centre to the spacecraft — in body
/// components (the torque is even in it, so nadir gives the same), `r_m`
/// the geocentric distance.
pub fn gravity_gradient_torque_b_nm(inertia_b_kg_m2: &Matrix3<f64>, zenith_b: &Vector3<f64>, r_m: f64) -> Vector3<f64> {
    3.0 * MU_EARTH_M3_S2 / r_m.powi(3) * zenith_b.cross(&(inertia_b_kg_m2 * zenith_b))
}
