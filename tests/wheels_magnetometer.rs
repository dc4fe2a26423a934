//! The magnetometer reads the tilted-dipole field in the body frame: its
//! samples, against the field computed here from an independent orbit
//! propagation (1 s RK4 steps instead of the plant's 1 ms) and the true
//! attitude of each sample, scatter with the configured noise (χ² per axis
//! ≈ 1) about the configured bias; the body-frame rotation is what makes
//! them agree.

use finepoint_plant::magnetic::DipoleField;
use finepoint_plant::orbit::{OrbitPropagator, OrbitState};
use finepoint_runtime::plant_sim::{ActuatorCommand, PlantSim};
use finepoint_runtime::scenario::{load_scenario, Scenario};
use nalgebra::Vector3;
use std::path::Path;

fn scenario() -> Scenario {
    load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/reaction-wheels.toml")).unwrap()
}

/// (reading − body-frame field, reading − inertial-frame field) per tick, T.
fn residuals(scn: &Scenario, ticks: usize) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let mut plant = PlantSim::new(scn).unwrap();
    let mut orbit = OrbitPropagator::new(OrbitState::from_elements(&scn.orbit.elements()));
    let jd0 = scn.epoch().unwrap().jd_utc();
    let field = DipoleField::igrf14_at_jd(jd0).unwrap();
    let mut out = Vec::new();
    for k in 0..ticks {
        let (sample, truth) = plant.sample();
        assert_eq!(sample.magnetometer_valid, 1);
        assert_eq!(sample.wheel_count, 4); // the shipped pyramid
        let b_n = field.field_eci_t(&orbit.state().r_eci_m, jd0 + k as f64 * scn.clock.period_s / 86_400.0);
        let b_b = truth.q_bn.inverse_transform_vector(&b_n);
        let m = Vector3::from(sample.magnetometer_b_t);
        out.push((m - b_b, m - b_n));
        plant.advance(&ActuatorCommand::default(), 0);
        orbit.step(scn.clock.period_s);
    }
    out
}

#[test]
fn readings_are_the_body_frame_field_plus_white_noise() {
    let scn = scenario();
    let sigma = scn.magnetometer.noise_t;
    let res = residuals(&scn, 300);
    let n = (res.len() * 3) as f64;
    let chi2 = res.iter().map(|(e, _)| e.norm_squared()).sum::<f64>() / (sigma * sigma) / n;
    // 900 draws: the mean of χ²(1) has σ = √(2/900) = 0.047.
    assert!((chi2 - 1.0).abs() < 0.2, "χ² per axis {chi2} (σ {sigma:e} T)");
    let mean = res.iter().map(|(e, _)| e).sum::<Vector3<f64>>() / res.len() as f64;
    assert!(mean.norm() < 5.0 * sigma / (res.len() as f64).sqrt() * 3f64.sqrt(), "mean residual {mean:?}");
    // Without the rotation into the body the readings are far off: the
    // test sees the frame.
    let wrong = res.iter().map(|(_, e)| e.norm()).sum::<f64>() / res.len() as f64;
    assert!(wrong > 1e2 * sigma, "inertial-frame residual {wrong:e} T");
}

#[test]
fn a_configured_bias_shifts_the_readings() {
    let mut scn = scenario();
    scn.magnetometer.bias_t = [2e-7, -1e-7, 5e-8];
    let res = residuals(&scn, 200);
    let mean = res.iter().map(|(e, _)| e).sum::<Vector3<f64>>() / res.len() as f64;
    let bias = Vector3::from(scn.magnetometer.bias_t);
    let tol = 5.0 * scn.magnetometer.noise_t / (res.len() as f64).sqrt();
    assert!((mean - bias).amax() < tol, "mean {mean:?} vs bias {bias:?}");
}

#[test]
fn the_ideal_torquer_carries_no_magnetometer_or_tachometer() {
    let scn = load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml")).unwrap();
    let mut plant = PlantSim::new(&scn).unwrap();
    let (s, _) = plant.sample();
    assert_eq!((s.wheel_count, s.magnetometer_valid, s.magnetometer_b_t, s.wheel_speed_rad_s), (0, 0, [0.0; 3], [0.0; 4]));
    assert!(plant.field_b_t().is_none());
}
