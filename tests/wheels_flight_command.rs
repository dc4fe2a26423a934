//! The controller node with reaction wheels: for scripted Estimates it
//! turns the law's net torque into wheel motor torques and a dipole such
//! that −Σ τ_j a_j + m × B̃ = Command.torque_b_nm (1e-12 relative, the axes
//! from the plant's wheel geometry); without a valid field the dipole is 0
//! and the wheels alone give the torque; with the ideal torquer (or an
//! Estimate without wheels) both stay 0. The flight model's torque limit is
//! the allocation's box unless `[flight_model] torque_limit_nm` says otherwise.

use finepoint_controller::wheels::WheelCommander;
use finepoint_msgs::{Command, Estimate};
use finepoint_runtime::nodes::ControllerNode;
use finepoint_runtime::scenario::{parse_scenario, Scenario};
use nalgebra::{UnitQuaternion, Vector3};
use std::path::Path;

fn paper_demo_text() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml");
    // A plant step that resolves 5000 rpm wheels (10 steps per revolution).
    std::fs::read_to_string(path).unwrap().replace("plant_step_s = 0.01", "plant_step_s = 0.001")
}

fn wheeled(extra: &str) -> Scenario {
    let text = format!("{}\n[actuator]\nkind = \"reaction_wheels\"\n{extra}", paper_demo_text());
    parse_scenario(&text, Path::new("wheels.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// An Estimate a few arcsec off the target, moving, with a disturbance estimate.
fn estimate(scn: &Scenario, tick: u64, wheel_count: u32, speeds: [f64; 4], field: [f64; 3], field_valid: u32) -> Estimate {
    let err = UnitQuaternion::from_scaled_axis(Vector3::new(3e-5, -2e-5, 1e-5) * (1.0 + tick as f64 * 0.1));
    let q = scn.target.attitude() * err;
    Estimate {
        tick,
        t_ns: tick * 1_000_000_000,
        valid: 1,
        q_bn: [q.w, q.i, q.j, q.k],
        omega_b_rad_s: [1e-6, -2e-6, 5e-7],
        torque_b_nm: [1e-7, -5e-8, 2e-8],
        wheel_speed_rad_s: speeds,
        magnetic_field_b_t: field,
        wheel_count,
        magnetic_field_valid: field_valid,
        ..Default::default()
    }
}

/// The net body torque of a command by the plant's laws: each rotor feels
/// its motor torque plus its bearing friction at speed Ω_j and the body the
/// opposite, −Σ a_j (τ_j + τ_f(Ω_j)); the dipole m × B̃; and the stored
/// momentum's gyroscopic torque at the estimated rate, −ω̂ × J_w Σ Ω_j a_j.
fn body_torque(scn: &Scenario, cmd: &Command, speeds: &[f64; 4], field: [f64; 3]) -> Vector3<f64> {
    let w = &scn.actuator.wheels;
    let axes = w.spin_axes_b();
    let mut wheels = Vector3::zeros();
    let mut h = Vector3::zeros();
    for (j, a) in axes.iter().enumerate() {
        let friction = -(w.viscous_nm_s_rad * speeds[j] + w.coulomb_nm * (speeds[j] / w.coulomb_smoothing_rad_s).tanh());
        wheels -= a * (cmd.wheel_torque_nm[j] + friction);
        h += a * (w.inertia_kg_m2 * speeds[j]);
    }
    let omega = Vector3::new(1e-6, -2e-6, 5e-7); // the scripted estimate's rate
    wheels + Vector3::from(cmd.dipole_b_am2).cross(&Vector3::from(field)) - omega.cross(&h)
}

#[test]
fn wheel_torques_and_dipole_give_the_commanded_body_torque() {
    for layout in ["orthogonal", "pyramid"] {
        let scn = wheeled(&format!("[actuator.wheels]\nlayout = \"{layout}\"\n[actuator.magnetorquer]\n"));
        let n = scn.actuator.wheels.count();
        let mut node = ControllerNode::from_scenario(&scn).unwrap();
        let field = [1.8e-5, -2.2e-5, 2.9e-5];
        for tick in 0..30 {
            let mut speeds = [0.0; 4];
            for (j, s) in speeds.iter_mut().enumerate().take(n) {
                *s = [210.0, -140.0, 95.0, -60.0][j] + tick as f64;
            }
            let cmd = node.handle(&estimate(&scn, tick, n as u32, speeds, field, 1));
            let want = Vector3::from(cmd.torque_b_nm);
            assert!(want.norm() > 1e-8, "{layout}: the law acts");
            let got = body_torque(&scn, &cmd, &speeds, field);
            assert!((got - want).norm() < 1e-12 * want.norm(), "{layout} tick {tick}: {got} vs {want}");
            assert!(Vector3::from(cmd.dipole_b_am2).norm() > 0.0, "{layout}: the wheels hold momentum, so a dipole");
            assert!(cmd.wheel_torque_nm[..n].iter().all(|t| *t != 0.0));
            assert!(cmd.wheel_torque_nm[n..].iter().all(|t| *t == 0.0));
        }
        // No valid field: no dipole, the wheels alone give the torque.
        let speeds = [100.0, -100.0, 100.0, -100.0];
        let cmd = node.handle(&estimate(&scn, 40, n as u32, speeds, field, 0));
        assert_eq!(cmd.dipole_b_am2, [0.0; 3]);
        let want = Vector3::from(cmd.torque_b_nm);
        assert!((body_torque(&scn, &cmd, &speeds, [0.0; 3]) - want).norm() < 1e-12 * want.norm());
    }
}

#[test]
fn without_magnetorquers_there_is_no_dipole() {
    let scn = wheeled("[actuator.wheels]\nlayout = \"pyramid\"\n");
    let mut node = ControllerNode::from_scenario(&scn).unwrap();
    let field = [1.8e-5, -2.2e-5, 2.9e-5];
    let speeds = [300.0, -100.0, 200.0, -50.0];
    let cmd = node.handle(&estimate(&scn, 3, 4, speeds, field, 1));
    assert_eq!(cmd.dipole_b_am2, [0.0; 3]);
    let want = Vector3::from(cmd.torque_b_nm);
    assert!((body_torque(&scn, &cmd, &speeds, field) - want).norm() < 1e-12 * want.norm());
}

#[test]
fn ideal_torquer_commands_stay_free_of_wheel_fields() {
    let text = paper_demo_text();
    let ideal = parse_scenario(&text, Path::new("ideal.toml")).unwrap();
    let mut node = ControllerNode::from_scenario(&ideal).unwrap();
    assert!(node.wheels().is_none());
    // Even an Estimate that (wrongly) reports wheels and a field.
    let cmd = node.handle(&estimate(&ideal, 2, 4, [100.0; 4], [2e-5; 3], 1));
    assert_eq!((cmd.wheel_torque_nm, cmd.dipole_b_am2), ([0.0; 4], [0.0; 3]));
    // And a wheeled scenario whose Estimate reports no wheels leaves them 0.
    let scn = wheeled("[actuator.magnetorquer]\n");
    let mut node = ControllerNode::from_scenario(&scn).unwrap();
    let cmd = node.handle(&estimate(&scn, 2, 0, [0.0; 4], [2e-5; 3], 1));
    assert_eq!((cmd.wheel_torque_nm, cmd.dipole_b_am2), ([0.0; 4], [0.0; 3]));
}

#[test]
fn flight_model_torque_limit_defaults_to_the_wheel_box() {
    let scn = wheeled("[actuator.wheels]\nlayout = \"pyramid\"\n[actuator.magnetorquer]\n");
    let flight = scn.flight_model().unwrap();
    // The box's closed form: (0.95 · 8 mN·m − τ_f(5000 rpm)) / (¾√3) − |0.4·(1,1,1)| · 70 µT.
    let om_max = 5000.0 * std::f64::consts::TAU / 60.0;
    let tau_f = 1e-7 * om_max + 2e-5 * om_max.tanh();
    let expected = (0.95 * 8e-3 - tau_f) / (0.75 * 3f64.sqrt()) - (3.0 * 0.16f64).sqrt() * 7e-5;
    assert!((flight.torque_limit_nm - expected).abs() < 1e-15, "{} vs {expected}", flight.torque_limit_nm);
    let w = WheelCommander::new(&scn.actuator.wheels, scn.actuator.magnetorquer.as_ref(), &scn.controller).unwrap();
    assert_eq!(flight.torque_limit_nm, w.torque_box_nm());
    assert_eq!(flight.wheels.as_ref(), Some(&scn.actuator.wheels));
    // The node's law plans with it: a huge error saturates at the box, not at 2 mN·m.
    let mut node = ControllerNode::from_scenario(&scn).unwrap();
    let mut e = estimate(&scn, 0, 4, [0.0; 4], [0.0; 3], 0);
    // (across the boresight: the roll loop is soft by default)
    let far = scn.target.attitude() * UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.3, 0.0));
    e.q_bn = [far.w, far.i, far.j, far.k];
    let cmd = node.handle(&e);
    // (reported as the wheels give it: within the drive's LSB, 2.44e-7 N·m)
    assert!((cmd.torque_b_nm[1].abs() - expected).abs() < 2.5e-7, "{:?}", cmd.torque_b_nm);
    // An explicit [flight_model] torque_limit_nm wins; the ideal torquer keeps the actuator's.
    let own = wheeled("[flight_model]\ntorque_limit_nm = 1e-3\n");
    assert_eq!(own.flight_model().unwrap().torque_limit_nm, 1e-3);
    let ideal = parse_scenario(&paper_demo_text(), Path::new("ideal.toml")).unwrap();
    let f = ideal.flight_model().unwrap();
    assert_eq!((f.torque_limit_nm, f.wheels, f.magnetorquer), (ideal.actuator.ideal_torque_limit_nm(), None, None));
}
