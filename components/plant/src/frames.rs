//! Frames and the attitude convention — stated here once for all of finepoint.
//!
//! * **N** — the inertial frame, Earth-centred (ECI, mean equator of J2000).
//! * **B** — the spacecraft body frame: +x is the telescope boresight, axes
//!   along the 6U box edges (0.3 m × 0.2 m × 0.1 m).
//!
//! `q_bn` is the attitude of **B relative to N**, a Hamilton unit quaternion
//! stored **scalar-first** `[w, x, y, z]` on the wire and in files. As a
//! rotation operator it takes body-frame components to inertial ones:
//! `v_n = q_bn ⊗ v_b ⊗ q_bn*`, i.e. `q_bn.transform_vector(&v_b)` in
//! nalgebra, and `v_b = q_bn.inverse_transform_vector(&v_n)`. The direction
//! cosine matrix `C_bn` (inertial → body) is therefore `R(q_bn)ᵀ`.
//!
//! With this convention the kinematics are `q̇_bn = ½ q_bn ⊗ (0, ω_b)`, with
//! `ω_b` the body rate relative to N in body components, and frames chain by
//! right-multiplication: `q_cn = q_bn ⊗ q_cb`. A small body-frame error
//! `δθ_b` perturbs an attitude as `q_bn ⊗ δq(δθ_b)`.
//!
//! ```
//! use finepoint_plant::frames::{body_to_inertial, inertial_to_body, quat_from_wxyz, quat_to_wxyz};
//! use nalgebra::{UnitQuaternion, Vector3};
//! // Body yawed +90° about the common z axis: the body's x axis points along inertial y.
//! let q_bn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
//! let x_n = body_to_inertial(&q_bn, &Vector3::x());
//! assert!((x_n - Vector3::y()).norm() < 1e-15);
//! assert!((inertial_to_body(&q_bn, &Vector3::y()) - Vector3::x()).norm() < 1e-15);
//! let wxyz = quat_to_wxyz(&q_bn);
//! assert!((wxyz[0] - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15);
//! assert!(quat_from_wxyz(wxyz).angle_to(&q_bn) < 1e-12);
//! ```

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Components of a body-frame vector expressed in the inertial frame.
pub fn body_to_inertial(q_bn: &UnitQuaternion<f64>, v_b: &Vector3<f64>) -> Vector3<f64> {
    q_bn.transform_vector(v_b)
}

/// Components of an inertial-frame vector expressed in the body frame.
pub fn inertial_to_body(q_bn: &UnitQuaternion<f64>, v_n: &Vector3<f64>) -> Vector3<f64> {
    q_bn.inverse_transform_vector(v_n)
}

/// Direction cosine matrix `C_bn` (maps inertial components to body components).
pub fn dcm_bn(q_bn: &UnitQuaternion<f64>) -> Matrix3<f64> {
    q_bn.to_rotation_matrix().matrix().transpose()
}

/// Scalar-first `[w, x, y, z]` components, the wire and file order.
pub fn quat_to_wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// Build a unit quaternion from scalar-first `[w, x, y, z]` (normalised).
pub fn quat_from_wxyz(wxyz: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(wxyz[0], wxyz[1], wxyz[2], wxyz[3]))
}

/// The quaternion of a small (or large) rotation vector `θ` (axis × angle, rad).
pub fn quat_from_rotation_vector(theta: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_scaled_axis(*theta)
}

/// Body-frame attitude error of `q_bn` relative to a reference `q_rn`:
/// the rotation vector of `q_rn* ⊗ q_bn` (rad), shortest way round.
pub fn attitude_error_rad(q_rn: &UnitQuaternion<f64>, q_bn: &UnitQuaternion<f64>) -> Vector3<f64> {
    let dq = q_rn.inverse() * q_bn;
    // Take the short way: flip a negative scalar part.
    let dq = if dq.w < 0.0 { UnitQuaternion::new_unchecked(-dq.into_inner()) } else { dq };
    dq.scaled_axis()
}

/// Skew-symmetric cross-product matrix `[v×]`, so that `[v×] w = v × w`.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    v.cross_matrix()
}
