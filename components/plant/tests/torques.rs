//! Disturbance torques against hand computations and symmetry: gravity
//! gradient in a hand-worked configuration, drag and solar pressure that
//! cancel on a centred box and scale with the centre-of-mass offset.

use finepoint_plant::constants::MU_EARTH_M3_S2;
use finepoint_plant::disturbances::*;
use finepoint_plant::spacecraft::{Spacecraft, SpacecraftConfig};
use nalgebra::{Matrix3, Vector3};

#[test]
fn gravity_gradient_hand_computed() {
    // J = diag(1, 2, 3), n̂ = (1, 1, 0)/√2: J n̂ = (1, 2, 0)/√2 and
    // n̂ × J n̂ = (0, 0, ½). τ = 3μ/r³ · (0, 0, ½).
    let j = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
    let n = Vector3::new(1.0, 1.0, 0.0).normalize();
    let r = 7.0e6;
    let tau = gravity_gradient_torque_b_nm(&j, &n, r);
    let expect = 3.0 * MU_EARTH_M3_S2 / (r * r * r) * 0.5;
    assert!(tau.x.abs() < 1e-20 && tau.y.abs() < 1e-20);
    assert!((tau.z - expect).abs() < 1e-15 * expect);
    // Nadir along a principal axis: no torque.
    assert_eq!(gravity_gradient_torque_b_nm(&j, &Vector3::x(), r), Vector3::zeros());
}

#[test]
fn drag_and_solar_torques_cancel_on_a_centred_box() {
    let sc = Spacecraft::default();
    let v = Vector3::new(5000.0, -3000.0, 4000.0);
    let s = Vector3::new(0.3, 0.5, -0.8).normalize();
    assert!(drag_torque_b_nm(&sc, 1e-12, &v).norm() < 1e-22);
    assert!(solar_torque_b_nm(&sc, &s, 4.56e-6).norm() < 1e-22);
}

#[test]
fn drag_torque_is_offset_cross_total_force() {
    // With the CG moved by d, τ = (c_i − d) × F_i summed = −d × ΣF (the
    // centred part cancels). Flow head-on to +x: only the +x face is hit.
    let cfg = SpacecraftConfig { cg_offset_m: [0.0, 0.02, 0.0], ..Default::default() };
    let sc = cfg.build().unwrap();
    let (rho, speed) = (3e-12, 7600.0);
    let v = Vector3::new(speed, 0.0, 0.0);
    let f_expect = -0.5 * rho * 2.3 * speed * speed * 0.02; // along x
    let tau = drag_torque_b_nm(&sc, rho, &v);
    // −d × F = −(0, 0.02, 0) × (F, 0, 0) = (0, 0, 0.02 F)
    let expect = Vector3::new(0.0, 0.0, 0.02 * f_expect);
    assert!((tau - expect).norm() < 1e-12 * expect.norm(), "{tau} vs {expect}");
}

#[test]
fn solar_force_on_a_face_hand_computed() {
    // Sun along the +z face normal: F = −P A [2(Rd/3 + Rs) + (1 − Rs)] n̂.
    let sc = Spacecraft::default();
    let face = sc.faces[4];
    assert_eq!(face.normal_b, Vector3::z());
    let p = 4.56e-6;
    let f = solar_face_force_b_n(&face, &sc.optics, &Vector3::z(), p);
    let k = 2.0 * (0.23333 / 3.0 + 0.3) + (1.0 - 0.3);
    assert!((f.z + p * 0.06 * k).abs() < 1e-18);
    // Back-lit face: no force.
    assert_eq!(solar_face_force_b_n(&sc.faces[5], &sc.optics, &Vector3::z(), p), Vector3::zeros());
    // Pressure falls as 1/r².
    assert!((solar_pressure_n_m2(2.0 * finepoint_plant::constants::AU_M) - p / 4.0).abs() < 1e-20);
}
