//! A truth simulation drawn from the filter's own model (rigid body, torque
//! whose rate is a random walk, Farrenkopf gyro, star tracker, telescope),
//! so that a consistent filter must pass chi-square bounds.

// Shared by several test binaries; each uses only part of it.
#![allow(dead_code)]

use finepoint_estimator::{Measurements, Mekf, MekfConfig, SensorModel};
use finepoint_plant::attitude::{AttitudeState, RigidBody};
use finepoint_plant::frames::attitude_error_rad;
use finepoint_sensors::gyro::Gyro;
use finepoint_sensors::noise::normal3;
use finepoint_sensors::star_tracker::{StarTracker, StarTrackerConfig};
use finepoint_sensors::telescope::{Telescope, TelescopeConfig};
use nalgebra::{Matrix3, SMatrix, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

pub const DT: f64 = 1.0;

pub fn inertia() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(0.041667, 0.083333, 0.108333))
}

/// Per-step outputs of one run.
pub struct Step {
    pub nees: f64,
    pub torque_err: Vector3<f64>,
    pub torque_true: Vector3<f64>,
    pub q_norm_err: f64,
}

/// Run the filter for `ticks` against a truth drawn with `seed`.
/// `torque0` is the initial true torque; its rate random-walks with the filter's density.
pub fn run(seed: u64, ticks: usize, torque0: Vector3<f64>, telescope_every: usize, jitter_nm: f64) -> Vec<Step> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let star_n = Vector3::new(0.3, 0.9, 0.3).normalize();
    // Body +x towards the star.
    let q0 = UnitQuaternion::rotation_between(&Vector3::x(), &star_n).unwrap();
    let cfg = MekfConfig::default();
    let body = RigidBody::new(inertia()).unwrap();
    let gyro_cfg = finepoint_sensors::gyro::GyroConfig::default();
    let mut gyro = Gyro::new(&gyro_cfg).unwrap();
    let st = StarTracker::new(&StarTrackerConfig::default()).unwrap();
    let tel = Telescope::new(&TelescopeConfig::default(), &Default::default(), 1.0 / DT).unwrap();
    let mut model = SensorModel::paper_default(inertia(), star_n);
    model.star_tracker_cov_b = st.covariance_b();
    let mut f = Mekf::new(model, cfg.clone(), DT).unwrap();
    let mut s = AttitudeState { q_bn: q0, omega_b_rad_s: Vector3::new(1e-6, -2e-6, 5e-7) };
    let (mut tau, mut tau_dot) = (torque0, Vector3::zeros());
    let mut applied = Vector3::zeros();
    let mut out = Vec::with_capacity(ticks);
    for k in 0..ticks {
        let b0 = gyro.bias_rad_s();
        let w = gyro.sample(&s.omega_b_rad_s, DT, &mut rng);
        let b_true = 0.5 * (b0 + gyro.bias_rad_s());
        let m = Measurements {
            gyro_rad_s: Some(w),
            star_tracker_q_bn: Some(st.sample(&s.q_bn, &mut rng)),
            telescope_los_rad: {
                let t = tel.sample(&s.q_bn, &star_n, &mut rng);
                (k % telescope_every == 0 && t.valid).then_some(t.los_rad)
            },
            applied_torque_b_nm: applied,
        };
        let x = *f.step(&m).unwrap();
        let e = [
            attitude_error_rad(&x.q_bn, &s.q_bn),
            s.omega_b_rad_s - x.omega_b_rad_s,
            b_true - x.gyro_bias_rad_s,
            tau - x.torque_b_nm,
            tau_dot - x.torque_rate_b_nm_s,
        ];
        let mut ev = SMatrix::<f64, 15, 1>::zeros();
        for (i, v) in e.iter().enumerate() {
            ev.fixed_rows_mut::<3>(3 * i).copy_from(v);
        }
        let nees = ev.dot(&f.covariance().cholesky().unwrap().solve(&ev));
        out.push(Step { nees, torque_err: e[3], torque_true: tau, q_norm_err: (x.q_bn.norm() - 1.0).abs() });
        // A known command that roughly cancels the torque (keeping the star
        // in the field), then the truth moves on under the model.
        applied = -tau + Vector3::new(1e-8 * (k as f64 * 0.05).sin(), -5e-9, 2e-9) + normal3(&mut rng) * jitter_nm;
        let sub = 100;
        let h = DT / sub as f64;
        for _ in 0..sub {
            s = body.step(&s, &(applied + tau), h);
            // The filter's own process noises: rate, torque and torque rate.
            s.omega_b_rad_s += cfg.rate_noise_rad_s_per_rts * h.sqrt() * normal3(&mut rng);
            tau += tau_dot * h + cfg.torque_noise_nm_per_rts * h.sqrt() * normal3(&mut rng);
            tau_dot += cfg.torque_rate_noise_nm_s_per_rts * h.sqrt() * normal3(&mut rng);
        }
    }
    out
}

/// χ² quantile by the Wilson–Hilferty approximation.
pub fn chi2_quantile(dof: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * dof);
    dof * (1.0 - a + z * a.sqrt()).powi(3)
}
