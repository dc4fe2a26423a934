//! Environmental disturbance torques on the spacecraft: gravity gradient,
//! per-face aerodynamic drag and per-face solar radiation pressure. Each is
//! callable on its own; [`total_torque_b_nm`] evaluates the environment at
//! one instant and sums them.
//!
//! Forces act at face centroids; the lever arm is the centroid relative to
//! the centre of mass. For a centred box the drag and solar torques cancel
//! exactly (Σ A_i L_i = volume on every axis), so the centre-of-mass offset
//! is what makes them.

mod drag;
mod gravity_gradient;
mod solar_pressure;

pub use drag::{drag_face_force_b_n, drag_torque_b_nm};
pub use gravity_gradient::gravity_gradient_torque_b_nm;
pub use solar_pressure::{solar_face_force_b_n, solar_pressure_n_m2, solar_torque_b_nm};

use crate::constants::OMEGA_EARTH_RAD_S;
use crate::environment::{shadow_factor, sun_position_eci_m, HarrisPriester};
use crate::frames::inertial_to_body;
use crate::orbit::OrbitState;
use crate::spacecraft::Spacecraft;
use nalgebra::{UnitQuaternion, Vector3};

/// Everything the torque models need at one instant, in the body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisturbanceInputs {
    /// Geocentric position, ECI, m.
    pub r_eci_m: Vector3<f64>,
    /// Local zenith (the unit vector from Earth's centre to the spacecraft), body frame.
    pub zenith_b: Vector3<f64>,
    /// Velocity relative to the co-rotating atmosphere, body frame, m/s.
    pub v_rel_b_m_s: Vector3<f64>,
    /// Atmospheric density, kg/m³.
    pub density_kg_m3: f64,
    /// Unit vector from the spacecraft to the Sun, body frame.
    pub sun_b: Vector3<f64>,
    /// Solar pressure at the spacecraft's distance from the Sun, N/m².
    pub solar_pressure_n_m2: f64,
    /// Shadow factor ν ∈ [0, 1].
    pub shadow: f64,
}

impl DisturbanceInputs {
    /// Evaluate the environment (Harris–Priester, Sun, eclipse) for a
    /// spacecraft in `orbit` at Julian date `jd` with attitude `q_bn`.
    pub fn at(orbit: &OrbitState, jd: f64, q_bn: &UnitQuaternion<f64>) -> Self {
        Self::with_atmosphere(orbit, jd, q_bn, &HarrisPriester::default())
    }

    /// As [`DisturbanceInputs::at`] with an explicit atmosphere model.
    pub fn with_atmosphere(orbit: &OrbitState, jd: f64, q_bn: &UnitQuaternion<f64>, atm: &HarrisPriester) -> Self {
        let r = orbit.r_eci_m;
        let r_sun = sun_position_eci_m(jd);
        let omega_earth = Vector3::new(0.0, 0.0, OMEGA_EARTH_RAD_S);
        let v_rel_n = orbit.v_eci_m_s - omega_earth.cross(&r);
        let to_sun = r_sun - r;
        Self {
            r_eci_m: r,
            zenith_b: inertial_to_body(q_bn, &r.normalize()),
            v_rel_b_m_s: inertial_to_body(q_bn, &v_rel_n),
            density_kg_m3: atm.density_kg_m3(&r, &r_sun),
            sun_b: inertial_to_body(q_bn, &to_sun.normalize()),
            solar_pressure_n_m2: solar_pressure_n_m2(to_sun.norm()),
            shadow: shadow_factor(&r, &r_sun),
        }
    }
}

/// The disturbance torques at one instant, body frame, N·m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisturbanceTorques {
    /// Gravity-gradient torque.
    pub gravity_gradient_b_nm: Vector3<f64>,
    /// Aerodynamic drag torque.
    pub drag_b_nm: Vector3<f64>,
    /// Solar radiation pressure torque.
    pub solar_b_nm: Vector3<f64>,
}

impl DisturbanceTorques {
    /// The sum of all three.
    pub fn total(&self) -> Vector3<f64> {
        self.gravity_gradient_b_nm + self.drag_b_nm + self.solar_b_nm
    }
}

/// Every disturbance torque on `sc` for the environment `inp`.
pub fn total_torque_b_nm(sc: &Spacecraft, inp: &DisturbanceInputs) -> DisturbanceTorques {
    DisturbanceTorques {
        gravity_gradient_b_nm: gravity_gradient_torque_b_nm(&sc.inertia_b_kg_m2, &inp.zenith_b, inp.r_eci_m.norm()),
        drag_b_nm: drag_torque_b_nm(sc, inp.density_kg_m3, &inp.v_rel_b_m_s),
        solar_b_nm: solar_torque_b_nm(sc, &inp.sun_b, inp.shadow * inp.solar_pressure_n_m2),
    }
}
