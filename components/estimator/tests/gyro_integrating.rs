//! An integrating gyro (`SensorModel::gyro_integrating`): each sample is the
//! mean rate over its period. Truth in closed form: from rest, a constant
//! commanded torque u about the z principal axis gives ω(t) = (u/J_z) t
//! along z (no gyroscopic coupling), attitude angle (u/J_z) t²/2, and the
//! period's mean rate (u/J_z)(t_k − T/2). Fed exact mean rates and exact
//! star-tracker attitudes, the filter that knows its gyro integrates keeps
//! the rate estimate on the truth; one that takes the mean for the end
//! rate is biased by (u/J_z) T/2 — the measurement model is what is tested.

use finepoint_estimator::{Measurements, Mekf, MekfConfig, SensorModel, TorqueInput};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

fn max_rate_error(integrating: bool) -> f64 {
    let j = Matrix3::from_diagonal(&Vector3::new(0.041667, 0.083333, 0.108333));
    let star_n = Vector3::x();
    let mut model = SensorModel::paper_default(j, star_n);
    model.gyro_integrating = integrating;
    let mut f = Mekf::new(model, MekfConfig::default(), 1.0).unwrap();
    let u = 1e-4; // N·m about z: α = 9.2e-4 rad/s², α T/2 = 4.6e-4 rad/s ≫ the gyro's 1e-6
    let alpha = u / j[(2, 2)];
    let torque = TorqueInput { previous_b_nm: Vector3::new(0.0, 0.0, u), current_b_nm: Vector3::new(0.0, 0.0, u), switch_s: 0.0 };
    let mut worst: f64 = 0.0;
    for k in 0..30u32 {
        let t = k as f64;
        let mean_rate = if k == 0 { 0.0 } else { alpha * (t - 0.5) };
        let q = UnitQuaternion::from_scaled_axis(Vector3::z() * (0.5 * alpha * t * t));
        let m = Measurements {
            gyro_rad_s: Some(Vector3::new(0.0, 0.0, mean_rate)),
            star_tracker_q_bn: Some(q),
            telescope_los_rad: None,
            commanded_torque: torque,
        };
        let x = *f.step(&m).unwrap();
        if k >= 10 {
            worst = worst.max((x.omega_b_rad_s - Vector3::new(0.0, 0.0, alpha * t)).norm());
        }
    }
    worst
}

#[test]
fn an_integrating_gyro_is_read_as_the_mean_rate_over_its_period() {
    let alpha_half_t = 1e-4 / 0.108333 / 2.0;
    let modelled = max_rate_error(true);
    let as_instant = max_rate_error(false);
    assert!(modelled < 0.01 * alpha_half_t, "rate error {modelled} rad/s with the mean-rate model");
    assert!(as_instant > 0.5 * alpha_half_t, "rate error {as_instant} rad/s read as the end rate (αT/2 = {alpha_half_t})");
}
