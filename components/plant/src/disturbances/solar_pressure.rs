//! Solar radiation pressure per face:
//! F_i = −P ν A_i max(cos θ_i, 0) [2(R_diff/3 + R_spec cos θ_i) n̂_i + (1 − R_spec) ŝ],
//! cos θ_i = n̂_i·ŝ, acting at the face centroid.

use crate::constants::{AU_M, SOLAR_PRESSURE_1AU_N_M2};
use crate::spacecraft::{Face, Optics, Spacecraft};
use nalgebra::Vector3;

/// Solar pressure P at `sun_distance_m` from the Sun, N/m² (1/r² law).
pub fn solar_pressure_n_m2(sun_distance_m: f64) -> f64 {
    SOLAR_PRESSURE_1AU_N_M2 * (AU_M / sun_distance_m).powi(2)
}

/// Solar pressure force on one face, body frame, N. `pressure_n_m2` is
/// P·ν (already scaled by distance and shadow).
pub fn solar_face_force_b_n(face: &Face, optics: &Optics, sun_b: &Vector3<f64>, pressure_n_m2: f64) -> Vector3<f64> {
    let cos_theta = face.normal_b.dot(sun_b);
    if cos_theta <= 0.0 || pressure_n_m2 == 0.0 {
        return Vector3::zeros();
    }
    let normal_part = 2.0 * (optics.diffuse / 3.0 + optics.specular * cos_theta);
    -pressure_n_m2 * face.area_m2 * cos_theta * (normal_part * face.normal_b + (1.0 - optics.specular) * sun_b)
}

/// Total solar pressure torque about the centre of mass, body frame, N·m.
pub fn solar_torque_b_nm(sc: &Spacecraft, sun_b: &Vector3<f64>, pressure_n_m2: f64) -> Vector3<f64> {
    sc.faces.iter().fold(Vector3::zeros(), |acc, face| {
        let f = solar_face_force_b_n(face, &sc.optics, sun_b, pressure_n_m2);
        acc + sc.lever_arm_b_m(face).cross(&f)
    })
}
