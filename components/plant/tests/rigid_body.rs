//! Guards the attitude integrator: a torque-free asymmetric body tumbling
//! near its intermediate axis conserves inertial angular momentum and
//! kinetic energy to integration accuracy; the quaternion stays unit; a
//! constant torque about a principal axis gives the closed-form spin-up.

use finepoint_plant::actuator::TorqueActuator;
use finepoint_plant::attitude::{AttitudeState, RigidBody};
use finepoint_plant::spacecraft::Spacecraft;
use nalgebra::{UnitQuaternion, Vector3};

#[test]
fn torque_free_conserves_momentum_and_energy() {
    let body = RigidBody::new(Spacecraft::default().inertia_b_kg_m2).unwrap();
    let s0 = AttitudeState {
        q_bn: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
        omega_b_rad_s: Vector3::new(0.01, 0.3, 0.02), // near the unstable axis
    };
    let h0 = body.angular_momentum_n(&s0);
    let e0 = body.kinetic_energy_j(&s0);
    let mut s = s0;
    for _ in 0..600 {
        s = body.propagate(&s, &Vector3::zeros(), 1.0, 0.01);
        assert!((s.q_bn.norm() - 1.0).abs() < 1e-15);
    }
    let dh = (body.angular_momentum_n(&s) - h0).norm() / h0.norm();
    let de = (body.kinetic_energy_j(&s) - e0).abs() / e0;
    assert!(dh < 1e-9, "relative momentum drift {dh}");
    assert!(de < 1e-9, "relative energy drift {de}");
    // The motion really is a tumble, not a trivial spin.
    assert!((s.omega_b_rad_s - s0.omega_b_rad_s).norm() > 0.05);
}

#[test]
fn constant_torque_spin_up_closed_form() {
    let body = RigidBody::new(Spacecraft::default().inertia_b_kg_m2).unwrap();
    let tau = Vector3::new(0.0, 0.0, 1e-3);
    let s0 = AttitudeState { q_bn: UnitQuaternion::identity(), omega_b_rad_s: Vector3::zeros() };
    let s = body.propagate(&s0, &tau, 10.0, 0.01);
    let izz = 0.108_333_333_333;
    let w = 1e-3 / izz * 10.0;
    assert!((s.omega_b_rad_s.z - w).abs() < 1e-9);
    // Angle = ½ α t².
    let angle = 0.5 * 1e-3 / izz * 100.0;
    assert!((s.q_bn.angle() - angle).abs() < 1e-8);
}

#[test]
fn actuator_saturates_each_axis() {
    let act = TorqueActuator::default();
    let out = act.apply(&Vector3::new(5e-3, -1e-3, -9.0));
    assert_eq!(out, Vector3::new(2e-3, -1e-3, -2e-3));
    assert_eq!(act.apply(&Vector3::new(f64::NAN, 0.0, 0.0)).x, 0.0);
    assert!(TorqueActuator::new(0.0).is_err());
    assert!(TorqueActuator::new(f64::INFINITY).is_err());
}
