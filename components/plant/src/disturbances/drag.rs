//! Aerodynamic drag per face: F_i = −½ ρ Cd |v_rel| v_rel A_i max(n̂_i·v̂_rel, 0),
//! acting at the face centroid.

use crate::spacecraft::{Face, Spacecraft};
use nalgebra::Vector3;

/// Drag force on one face, body frame, N.
pub fn drag_face_force_b_n(face: &Face, drag_coefficient: f64, density_kg_m3: f64, v_rel_b_m_s: &Vector3<f64>) -> Vector3<f64> {
    let speed = v_rel_b_m_s.norm();
    if speed == 0.0 || density_kg_m3 == 0.0 {
        return Vector3::zeros();
    }
    let cos_incidence = face.normal_b.dot(v_rel_b_m_s) / speed;
    -0.5 * density_kg_m3 * drag_coefficient * speed * v_rel_b_m_s * face.area_m2 * cos_incidence.max(0.0)
}

/// Total drag torque about the centre of mass, body frame, N·m.
pub fn drag_torque_b_nm(sc: &Spacecraft, density_kg_m3: f64, v_rel_b_m_s: &Vector3<f64>) -> Vector3<f64> {
    sc.faces.iter().fold(Vector3::zeros(), |acc, face| {
        let f = drag_face_force_b_n(face, sc.drag_coefficient, density_kg_m3, v_rel_b_m_s);
        acc + sc.lever_arm_b_m(face).cross(&f)
    })
}
