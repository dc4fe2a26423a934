//! Body-plus-wheel momentum bookkeeping through PlantSim with scripted
//! commands (the flight side is not involved): a wheel torque command τ_j
//! changes rotor j's axial (absolute) momentum J_w (Ω_j + a_j·ω) by τ_j Δt
//! and the body's momentum by exactly the opposite (the total, inertial,
//! does not move); a magnetorquer dipole changes the total by ∫ m × B dt
//! and no rotor's axial momentum.
//! Momenta are computed here from the plant's attitude and the (exact)
//! tachometers, not by the plant's own momentum functions. Each effect is
//! the difference of two runs from the same state, one with and one
//! without the command, so the environment's own torques cancel.

use finepoint_plant::wheels::{WheelLayout, WheelSetConfig};
use finepoint_runtime::plant_sim::{ActuatorCommand, PlantSim};
use finepoint_runtime::scenario::{load_scenario, Scenario};
use nalgebra::{Matrix3, Vector3};
use std::path::Path;

fn scenario() -> Scenario {
    let mut scn = load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/reaction-wheels.toml")).unwrap();
    // No friction, quantization, noise or imbalance: only the commands act on the rotors.
    scn.actuator.wheels = WheelSetConfig {
        initial_speed_rpm: Some(vec![1000.0, -800.0, 1200.0]),
        ..WheelSetConfig::ideal(WheelLayout::Orthogonal)
    };
    scn
}

/// (body J_s ω, rotors Σ J_w (Ω_j + a_j·ω) a_j, total), inertial frame,
/// and each rotor's axial momentum J_w (Ω_j + a_j·ω) as a vector, N·m·s.
fn momenta(plant: &mut PlantSim, scn: &Scenario) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let j: Matrix3<f64> = scn.true_spacecraft().unwrap().inertia_b_kg_m2;
    let jw = scn.actuator.wheels.inertia_kg_m2;
    let (sample, _) = plant.sample();
    let att = *plant.attitude();
    let w = att.omega_b_rad_s;
    let axes = [Vector3::x(), Vector3::y(), Vector3::z()];
    let rotor_b: Vector3<f64> = (0..3).map(|k| axes[k] * jw * (sample.wheel_speed_rad_s[k] + axes[k].dot(&w))).sum();
    let total_b: Vector3<f64> = j * w + (0..3).map(|k| axes[k] * jw * sample.wheel_speed_rad_s[k]).sum::<Vector3<f64>>();
    let r = |v: Vector3<f64>| att.q_bn * v;
    let axial = Vector3::from_fn(|k, _| jw * (sample.wheel_speed_rad_s[k] + axes[k].dot(&w)));
    (r(total_b - rotor_b), r(rotor_b), r(total_b), axial)
}

/// Changes over one tick: body, rotors, total (inertial) and rotor axial momenta.
type Changes = [Vector3<f64>; 4];

/// Momentum changes over one tick under `cmd`, after one idle tick.
fn one_tick(scn: &Scenario, cmd: &ActuatorCommand) -> (Changes, Vector3<f64>, Vector3<f64>) {
    let mut plant = PlantSim::new(scn).unwrap();
    plant.advance(&ActuatorCommand::default(), 0);
    let (b0, r0, t0, a0) = momenta(&mut plant, scn);
    let q0 = plant.attitude().q_bn;
    let field0 = q0 * plant.field_b_t().unwrap();
    plant.advance(cmd, 0);
    let (b1, r1, t1, a1) = momenta(&mut plant, scn);
    let field1 = plant.attitude().q_bn * plant.field_b_t().unwrap();
    ([b1 - b0, r1 - r0, t1 - t0, a1 - a0], field0, field1)
}

#[test]
fn a_wheel_torque_moves_momentum_from_the_body_to_the_rotors() {
    let scn = scenario();
    let tau = [2e-4, -1e-4, 3e-4];
    let cmd = ActuatorCommand { wheel_torque_nm: [tau[0], tau[1], tau[2], 0.0], ..Default::default() };
    let ([db, dr, dt, da], _, _) = one_tick(&scn, &cmd);
    let ([db0, dr0, dt0, da0], _, _) = one_tick(&scn, &ActuatorCommand::default());
    let expected = Vector3::new(tau[0], tau[1], tau[2]);
    // Each rotor's axial momentum gains τ_j over 1 s (no friction: without
    // the command it does not change at all).
    assert!(da0.norm() < 1e-15, "idle rotors changed by {da0:?}");
    assert!((da - expected).norm() < 1e-9 * expected.norm(), "rotors gained {da:?}, expected {expected:?}");
    // The body loses exactly what the rotors gain: the total does not move.
    let (body, rotor, total) = (db - db0, dr - dr0, dt - dt0);
    assert!(rotor.norm() > 0.9 * expected.norm(), "{rotor:?}");
    assert!((body + rotor).norm() < 1e-6 * expected.norm(), "body {body:?} vs rotors {rotor:?}");
    assert!(total.norm() < 1e-6 * expected.norm(), "total moved by {total:?}");
}

#[test]
fn a_magnetorquer_dipole_changes_the_total_by_m_cross_b() {
    let scn = scenario();
    let m_b = Vector3::new(0.3, -0.2, 0.1);
    let cmd = ActuatorCommand { dipole_b_am2: m_b, ..Default::default() };
    let ([_, _, dt, da], b0_n, b1_n) = one_tick(&scn, &cmd);
    let ([_, _, dt0, da0], _, _) = one_tick(&scn, &ActuatorCommand::default());
    // The body hardly turns (Δω ≈ 1e-4 rad/s): m in inertial axes is fixed,
    // and the field changes slowly along the orbit (trapezoid over the tick).
    let mut plant = PlantSim::new(&scn).unwrap();
    plant.advance(&ActuatorCommand::default(), 0);
    let m_n = plant.attitude().q_bn * m_b;
    let expected = 0.5 * (m_n.cross(&b0_n) + m_n.cross(&b1_n));
    let got = dt - dt0;
    assert!(expected.norm() > 3e-6, "a dipole of 0.37 A·m² in ≈ 30 µT: {expected:?}");
    assert!((got - expected).norm() < 5e-3 * expected.norm(), "total changed by {got:?}, m × B Δt = {expected:?}");
    // The magnetic torque acts on the body, not on the rotors' spin.
    assert!(da.norm() < 1e-15 && da0.norm() < 1e-15, "rotors' axial momenta changed by {da:?}");
}

#[test]
fn without_magnetorquers_a_dipole_command_does_nothing() {
    let mut scn = scenario();
    scn.actuator.magnetorquer = None;
    let cmd = ActuatorCommand { dipole_b_am2: Vector3::new(0.3, -0.2, 0.1), ..Default::default() };
    let ([_, _, dt, _], _, _) = one_tick(&scn, &cmd);
    let ([_, _, dt0, _], _, _) = one_tick(&scn, &ActuatorCommand::default());
    assert_eq!(dt, dt0);
}

#[test]
fn wheel_commands_are_held_and_switched_after_the_delay() {
    // The previous wheel command acts for the first d plant steps of the
    // interval, the new one for the rest: rotor 0's axial momentum gains
    // τ₀ d h + τ₁ (T − d h), exactly (no friction).
    let scn = scenario();
    let h = scn.clock.plant_step_s;
    let (tau0, tau1, d) = (3e-4, -1e-4, 300);
    let mut plant = PlantSim::new(&scn).unwrap();
    plant.advance(&ActuatorCommand { wheel_torque_nm: [tau0, 0.0, 0.0, 0.0], ..Default::default() }, 0);
    let (_, _, _, a0) = momenta(&mut plant, &scn);
    let (_, interval) = plant.advance(&ActuatorCommand { wheel_torque_nm: [tau1, 0.0, 0.0, 0.0], ..Default::default() }, d);
    assert_eq!(interval.switch_steps, d as u32);
    let (_, _, _, a1) = momenta(&mut plant, &scn);
    let expected = tau0 * d as f64 * h + tau1 * (scn.clock.period_s - d as f64 * h);
    assert!(((a1 - a0).x - expected).abs() < 1e-9 * tau0, "rotor 0 gained {:e}, expected {expected:e}", (a1 - a0).x);
}
