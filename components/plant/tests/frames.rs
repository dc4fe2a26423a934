//! Pins the attitude convention of `frames`: scalar-first Hamilton q_bn that
//! maps body components to inertial ones, right-multiplied frame chains, and
//! agreement with nalgebra's UnitQuaternion and with the DCM.

use finepoint_plant::frames::*;
use nalgebra::{UnitQuaternion, Vector3};
use std::f64::consts::FRAC_PI_2;

#[test]
fn rotating_a_known_vector() {
    // Body rolled +90° about x: body y points along inertial z.
    let q_bn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2);
    assert!((body_to_inertial(&q_bn, &Vector3::y()) - Vector3::z()).norm() < 1e-15);
    // Hand-written components: q = (cos 45°, sin 45°, 0, 0).
    let h = FRAC_PI_2 / 2.0;
    let w = quat_to_wxyz(&q_bn);
    assert!((w[0] - h.cos()).abs() < 1e-15 && (w[1] - h.sin()).abs() < 1e-15);
    assert!(w[2].abs() < 1e-15 && w[3].abs() < 1e-15);
}

#[test]
fn dcm_is_transpose_of_rotation_and_maps_inertial_to_body() {
    let q_bn = quat_from_wxyz([0.8, 0.2, -0.3, 0.4]);
    let v_n = Vector3::new(0.3, -1.2, 2.0);
    let via_dcm = dcm_bn(&q_bn) * v_n;
    assert!((via_dcm - inertial_to_body(&q_bn, &v_n)).norm() < 1e-14);
    // Explicit scalar-first formula: C_bn = (w² − |v|²)I + 2vvᵀ − 2w[v×].
    let [w, x, y, z] = quat_to_wxyz(&q_bn);
    let qv = Vector3::new(x, y, z);
    let c = nalgebra::Matrix3::identity() * (w * w - qv.norm_squared()) + 2.0 * qv * qv.transpose() - 2.0 * w * skew(&qv);
    assert!((c - dcm_bn(&q_bn)).norm() < 1e-14);
}

#[test]
fn composition_order_is_right_multiplication() {
    // C relative to B: +90° about body z; B relative to N: +90° about inertial x.
    let q_bn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2);
    let q_cb = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FRAC_PI_2);
    let q_cn = q_bn * q_cb;
    // C's x axis is B's y axis, which is N's z axis.
    assert!((body_to_inertial(&q_cn, &Vector3::x()) - Vector3::z()).norm() < 1e-15);
}

#[test]
fn kinematics_match_a_constant_rate_rotation() {
    // q̇ = ½ q ⊗ (0, ω) with constant ω integrates to q(t) = q0 ⊗ exp(ω t / 2).
    use finepoint_plant::attitude::{AttitudeState, RigidBody};
    let body = RigidBody::new(nalgebra::Matrix3::identity() * 0.1).unwrap();
    let omega = Vector3::new(0.01, -0.02, 0.03);
    let q0 = quat_from_wxyz([0.9, 0.1, 0.3, -0.2]);
    let s = AttitudeState { q_bn: q0, omega_b_rad_s: omega };
    // Spherical inertia: ω stays constant, so the closed form is exact.
    let out = body.propagate(&s, &Vector3::zeros(), 100.0, 0.01);
    let expect = q0 * quat_from_rotation_vector(&(omega * 100.0));
    assert!(out.q_bn.angle_to(&expect) < 1e-12, "{}", out.q_bn.angle_to(&expect));
}

#[test]
fn attitude_error_is_small_body_rotation() {
    let q_rn = quat_from_wxyz([0.6, 0.0, 0.8, 0.0]);
    let dtheta = Vector3::new(1e-5, -2e-5, 3e-5);
    let q_bn = q_rn * quat_from_rotation_vector(&dtheta);
    assert!((attitude_error_rad(&q_rn, &q_bn) - dtheta).norm() < 1e-15);
    // The sign ambiguity of quaternions does not flip the error.
    let neg = UnitQuaternion::new_unchecked(-q_bn.into_inner());
    assert!((attitude_error_rad(&q_rn, &neg) - dtheta).norm() < 1e-15);
}
