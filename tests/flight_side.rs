//! The flight side sees only what flight software would (issue 11):
//! * the estimator and controller are built from the flight model — the
//!   summary's flight inertia is the believed one, the plant's the true box;
//! * an unknown telescope misalignment moves the body, not the science
//!   line of sight (the telescope's true boresight), by its component
//!   across the boresight (small-angle geometry);
//! * the estimator learns the torque from the actuator's command report,
//!   never from the plant's saturated torque;
//! * a computational delay holds the previous command for that long, is
//!   recorded, changes the run and keeps it stable; a delay the plant step
//!   does not divide is refused naming the key;
//! * telescope outliers are rejected by the innovation gate and the loop
//!   still points below 0.4″.

use finepoint_controller::{Lqr, PointingModel};
use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::spacecraft::SpacecraftConfig;
use finepoint_runtime::commands::run::{execute, Collected, Transport};
use finepoint_runtime::nodes::{ControllerNode, EstimatorNode};
use finepoint_runtime::scenario::{load_scenario, parse_scenario, Scenario};
use finepoint_runtime::scheduler::Mode;
use nalgebra::{Matrix3, Vector3};
use std::path::Path;

fn scenario(name: &str) -> Scenario {
    load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs").join(format!("{name}.toml"))).unwrap()
}

fn run(scn: &Scenario) -> Collected {
    execute(scn, &Transport::Inproc, Mode::Lockstep).unwrap_or_else(|e| panic!("{}: {e}", scn.name))
}

#[test]
fn flight_model_inertia_is_the_believed_one_and_the_plant_the_true_box() {
    let scn = scenario("model-mismatch");
    let mut short = scn.clone();
    short.clock.duration_s = 5.0;
    let o = run(&short);
    // The true spacecraft: a uniform 0.3 × 0.2 × 0.1 m, 10 kg box (closed form).
    let (m, [x, y, z]) = (10.0, SpacecraftConfig::default().size_m);
    let box_diag = [m / 12.0 * (y * y + z * z), m / 12.0 * (x * x + z * z), m / 12.0 * (x * x + y * y)];
    let plant = Matrix3::from_row_slice(&o.summary.plant.inertia_kg_m2.concat());
    assert!((plant - Matrix3::from_diagonal(&Vector3::from(box_diag))).abs().max() < 1e-15, "{plant}");
    // The believed one: 10 % / 10° off, so neither equal nor absurd.
    let flight = Matrix3::from_row_slice(&o.summary.flight_model.inertia_kg_m2.concat());
    let rel = (flight - plant).norm() / plant.norm();
    assert!((0.01..0.6).contains(&rel), "relative inertia error {rel}");
    assert!((flight - flight.transpose()).abs().max() < 1e-15 && flight.cholesky().is_some());
    // What the nodes were really built from: the filter's model and the
    // controller's LQR gain are the flight model's, not the plant's.
    let est = EstimatorNode::from_scenario(&scn).unwrap();
    assert_eq!(est.filter().model().inertia_b_kg_m2, flight);
    let ctl = ControllerNode::from_scenario(&scn).unwrap();
    let gain = |j: &Matrix3<f64>| Lqr::new(&PointingModel::new(j, scn.clock.period_s), &scn.controller).unwrap().k;
    assert!((ctl.lqr().k - gain(&flight)).norm() < 1e-12 * gain(&flight).norm());
    assert!((ctl.lqr().k - gain(&plant)).norm() > 1e-3 * gain(&plant).norm());
    // Without the knobs the flight model is the nominal spacecraft.
    let nominal = run(&{
        let mut s = scenario("paper-demo");
        s.clock.duration_s = 5.0;
        s
    });
    assert_eq!(nominal.summary.flight_model.inertia_kg_m2, nominal.summary.plant.inertia_kg_m2);
}

#[test]
fn telescope_misalignment_moves_the_body_not_the_science_line_of_sight() {
    // The guide star is imaged on the science focal plane: the telescope's
    // true boresight is the science line of sight, so its mount error moves
    // the body, not the pointing (red when the metric takes body +x).
    let mut scn = scenario("paper-demo");
    scn.flight_model.telescope_misalignment_arcsec = 5.0;
    let phi = scn.sensor_mountings().telescope_misalignment.scaled_axis();
    assert!((phi.norm() / ARCSEC_RAD - 5.0).abs() < 1e-9);
    let o = run(&scn);
    let settled: Vec<_> = o.metrics.iter().skip(120).collect();
    let n = settled.len() as f64;
    let mean = |i: usize| settled.iter().map(|m| m.los_angles_rad[i]).sum::<f64>() / n / ARCSEC_RAD;
    for i in 0..2 {
        assert!(mean(i).abs() < 0.15, "science LOS axis {i}: mean {:.3}″, expected 0", mean(i));
    }
    // The body's +x carries the mount error: R_misᵀ s_b = x̂, so s_b ≈
    // (1, φ_z, −φ_y) and body +x sits at LOS angles (φ_z, −φ_y).
    let target_n = scn.target.direction_n();
    let body: Vec<[f64; 2]> = o
        .records
        .iter()
        .skip(120)
        .map(|r| finepoint_sensors::telescope::los_angles_rad(&r.truth.q_bn.inverse_transform_vector(&target_n)))
        .collect();
    let expected = [phi.z / ARCSEC_RAD, -phi.y / ARCSEC_RAD];
    for (i, e) in expected.iter().enumerate() {
        let m = body.iter().map(|a| a[i]).sum::<f64>() / body.len() as f64 / ARCSEC_RAD;
        assert!((m - e).abs() < 0.15, "body +x axis {i}: mean {m:.3}″, expected {e:.3}″");
    }
    assert!(o.summary.rms_los_arcsec < 0.5 * phi.yz().norm() / ARCSEC_RAD);
}

#[test]
fn the_estimator_is_told_the_command_not_the_saturated_torque() {
    let mut scn = scenario("slew");
    scn.clock.duration_s = 60.0;
    // The flight software believes 2 mN·m; the true actuator saturates at 1.
    scn.flight_model.torque_limit_nm = Some(2e-3);
    let o = run(&scn);
    let mut saturated = 0;
    for w in o.records.windows(2) {
        let (prev, next) = (&w[0], &w[1]);
        // What the estimator received at k+1 is the command of tick k ...
        assert_eq!(next.sample.command_current_b_nm, prev.command.torque_b_nm, "tick {}", next.sample.tick);
        assert_eq!(next.sample.command_switch_ns, 0);
        // ... and the plant produced its own saturation of it.
        let cmd = Vector3::from(prev.command.torque_b_nm);
        if cmd.amax() > 1e-3 {
            saturated += 1;
            assert!(prev.applied_b_nm.amax() <= 1e-3 && (cmd - prev.applied_b_nm).amax() > 0.0);
        }
    }
    assert!(saturated > 0, "the slew never commanded past the true limit");
}

#[test]
fn a_compute_delay_holds_the_previous_command_and_stays_stable() {
    let base = scenario("paper-demo");
    let mut scn = base.clone();
    scn.timing.compute_delay_s = 0.5;
    let (a, b) = (run(&base), run(&scn));
    assert_ne!(a.summary.digest, b.summary.digest);
    for r in &b.records {
        assert_eq!(r.interval.switch_steps, 50, "0.5 s at a 10 ms plant step");
    }
    for r in &b.records[1..] {
        assert_eq!(r.sample.command_switch_ns, 500_000_000);
    }
    assert!(b.summary.rms_los_settled_arcsec < 0.6, "delayed loop: {}″", b.summary.rms_los_settled_arcsec);
    let ten_hz = run(&scenario("delay-10hz"));
    assert!(ten_hz.summary.rms_los_settled_arcsec < 0.6, "10 Hz delayed: {}″", ten_hz.summary.rms_los_settled_arcsec);
}

#[test]
fn a_delay_the_plant_step_does_not_divide_is_refused_by_name() {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml")).unwrap();
    let bad = format!("{text}\n[timing]\ncompute_delay_s = 0.005\n");
    let e = parse_scenario(&bad, Path::new("bad.toml")).unwrap_err().to_string();
    assert!(e.contains("bad.toml") && e.contains("timing.compute_delay_s") && e.contains("plant_step_s"), "{e}");
    let too_long = format!("{text}\n[timing]\ncompute_delay_s = 1.0\n");
    let e = parse_scenario(&too_long, Path::new("bad.toml")).unwrap_err().to_string();
    assert!(e.contains("timing.compute_delay_s") && e.contains("period_s"), "{e}");
}

#[test]
fn telescope_outliers_are_gated_and_the_loop_still_points() {
    let mut scn = scenario("paper-demo");
    scn.telescope.outlier_probability = 0.02;
    scn.telescope.outlier_arcsec = 30.0;
    let o = run(&scn);
    let e = &o.summary.estimator;
    assert!(e.telescope_outliers_injected > 0);
    assert!(e.rejected.telescope > 0);
    // Every 30″ hit (60σ) is caught; at p = 0.999 a handful of honest
    // samples may be rejected too (expected 0.6 in 600, allow 5).
    let caught = o.records.iter().filter(|r| r.truth.telescope_outlier && r.estimate.rejected & 1 != 0).count() as u64;
    assert_eq!(caught, e.telescope_outliers_injected);
    assert!(e.rejected.telescope - caught <= 5, "false rejections {}", e.rejected.telescope - caught);
    assert!(o.summary.rms_los_arcsec < 0.4, "RMS LOS {}″", o.summary.rms_los_arcsec);
}

#[test]
fn no_valid_estimate_is_its_own_status() {
    use finepoint_msgs::{status, Estimate};
    let mut node = ControllerNode::from_scenario(&scenario("paper-demo")).unwrap();
    let c = node.handle(&Estimate { tick: 3, valid: 0, ..Default::default() });
    assert_eq!(c.status, status::NO_ESTIMATE);
    assert_eq!(c.torque_b_nm, [0.0; 3]);
    let mut lqr = ControllerNode::from_scenario(&scenario("lqr-baseline")).unwrap();
    assert_eq!(lqr.handle(&Estimate { valid: 0, ..Default::default() }).status, status::NO_ESTIMATE);
    assert_eq!(lqr.handle(&Estimate { valid: 1, ..Default::default() }).status, status::LQR);
}

#[test]
fn the_controllers_torque_limit_is_not_a_scenario_key() {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml")).unwrap();
    let bad = text.replace("horizon = 20", "horizon = 20\ntorque_limit_nm = 1e-3");
    let e = parse_scenario(&bad, Path::new("bad.toml")).unwrap_err().to_string();
    assert!(e.contains("bad.toml") && e.contains("torque_limit_nm"), "{e}");
}
