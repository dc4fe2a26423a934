//! A truth simulation drawn from the filter's own model (rigid body, torque
//! whose rate is a random walk, Farrenkopf gyro, star tracker, telescope),
//! so that a consistent filter must pass chi-square bounds.

// Shared by several test binaries; each uses only part of it.
#![allow(dead_code)]

use finepoint_estimator::{Measurements, Mekf, MekfConfig, RejectedFlags, SensorModel, TorqueInput};
use finepoint_plant::attitude::{AttitudeState, RigidBody};
use finepoint_plant::frames::attitude_error_rad;
use finepoint_sensors::gyro::Gyro;
use finepoint_sensors::noise::normal3;
use finepoint_sensors::star_tracker::{StarTracker, StarTrackerConfig};
use finepoint_sensors::telescope::{Telescope, TelescopeConfig, TelescopeNoise};
use nalgebra::{Matrix3, SMatrix, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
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
    /// Attitude error, estimate's body frame (true relative to estimated), rad.
    pub att_err: Vector3<f64>,
    /// A valid telescope sample was offered to the filter this step.
    pub telescope_offered: bool,
    /// That sample carried an injected outlier.
    pub telescope_outlier: bool,
    /// What the filter's χ² gate rejected this step.
    pub rejected: RejectedFlags,
}

impl Step {
    /// Line-of-sight error: the attitude error across the boresight (+x), rad.
    pub fn los_err(&self) -> f64 {
        self.att_err.y.hypot(self.att_err.z)
    }
}

/// One simulated run.
#[derive(Debug, Clone)]
pub struct RunSpec {
    pub seed: u64,
    pub ticks: usize,
    /// Initial true torque; its rate random-walks with the filter's density.
    pub torque0: Vector3<f64>,
    /// Offer a telescope sample every this many ticks.
    pub telescope_every: usize,
    /// 1σ of a known white torque added to the command each tick, N·m.
    pub jitter_nm: f64,
    /// The filter's tuning (the truth's process noises come from it too).
    pub cfg: MekfConfig,
    /// Hold the star in the field with a PD law on the true attitude (a
    /// known command, so the filter is told it), for long runs.
    pub hold_pointing: bool,
    /// Probability that a valid telescope sample gets an outlier.
    pub outlier_probability: f64,
    /// Size of an outlier (in a random direction across the boresight), rad.
    pub outlier_rad: f64,
    /// Telescope per-axis 1σ, arcsec (the truth's and the filter's).
    pub telescope_sigma_arcsec: f64,
    /// A step of the true external torque at the start of tick k — what the
    /// filter's smooth random-walk model does not expect (a shadow crossing).
    pub torque_step: Option<(usize, Vector3<f64>)>,
}

impl RunSpec {
    pub fn new(seed: u64, ticks: usize, torque0: Vector3<f64>, telescope_every: usize, jitter_nm: f64) -> Self {
        Self {
            seed,
            ticks,
            torque0,
            telescope_every,
            jitter_nm,
            cfg: MekfConfig::default(),
            hold_pointing: false,
            outlier_probability: 0.0,
            outlier_rad: 0.0,
            telescope_sigma_arcsec: 0.5,
            torque_step: None,
        }
    }
}

/// Run the filter for `ticks` against a truth drawn with `seed`.
/// `torque0` is the initial true torque; its rate random-walks with the filter's density.
pub fn run(seed: u64, ticks: usize, torque0: Vector3<f64>, telescope_every: usize, jitter_nm: f64) -> Vec<Step> {
    run_spec(&RunSpec::new(seed, ticks, torque0, telescope_every, jitter_nm))
}

/// Run one [`RunSpec`]. The truth and the sensor noise depend only on the
/// seed (not on the filter's gate), and outliers come from a generator of
/// their own, so runs that differ only in the filter's tuning are paired.
pub fn run_spec(spec: &RunSpec) -> Vec<Step> {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let mut outlier_rng = ChaCha8Rng::seed_from_u64(spec.seed.wrapping_add(0x9e37_79b9_7f4a_7c15));
    let star_n = Vector3::new(0.3, 0.9, 0.3).normalize();
    // Body +x towards the star.
    let q0 = UnitQuaternion::rotation_between(&Vector3::x(), &star_n).unwrap();
    let cfg = spec.cfg.clone();
    let body = RigidBody::new(inertia()).unwrap();
    let gyro_cfg = finepoint_sensors::gyro::GyroConfig::default();
    let mut gyro = Gyro::new(&gyro_cfg).unwrap();
    let st = StarTracker::new(&StarTrackerConfig::default()).unwrap();
    let noise = TelescopeNoise::Direct { sigma_arcsec: spec.telescope_sigma_arcsec };
    let tel = Telescope::new(&TelescopeConfig { noise, ..TelescopeConfig::default() }, &Default::default(), 1.0 / DT).unwrap();
    let mut model = SensorModel::paper_default(inertia(), star_n);
    model.telescope_sigma_rad = tel.sigma_rad();
    model.star_tracker_cov_b = st.covariance_b();
    let mut f = Mekf::new(model, cfg.clone(), DT).unwrap();
    let mut s = AttitudeState { q_bn: q0, omega_b_rad_s: Vector3::new(1e-6, -2e-6, 5e-7) };
    let (mut tau, mut tau_dot) = (spec.torque0, Vector3::zeros());
    let mut applied = Vector3::zeros();
    let mut exposure_mean_b: Option<Vector3<f64>> = None;
    let mut out = Vec::with_capacity(spec.ticks);
    for k in 0..spec.ticks {
        let b0 = gyro.bias_rad_s();
        let w = gyro.sample(&s.omega_b_rad_s, DT, &mut rng);
        let b_true = 0.5 * (b0 + gyro.bias_rad_s());
        let st_q = st.sample(&s.q_bn, &mut rng);
        // The telescope integrates over its exposure (the last period), as
        // the plant's does; the first sample is instantaneous.
        let t = match exposure_mean_b.take() {
            Some(mean_b) => tel.sample_direction(&mean_b, &mut rng, None),
            None => tel.sample(&s.q_bn, &star_n, &mut rng),
        };
        let telescope = (k % spec.telescope_every == 0 && t.valid).then_some(t.los_rad);
        let (u, a): (f64, f64) = (outlier_rng.random(), outlier_rng.random::<f64>() * std::f64::consts::TAU);
        let outlier = telescope.is_some() && u < spec.outlier_probability;
        let telescope =
            telescope.map(|l| if outlier { [l[0] + spec.outlier_rad * a.cos(), l[1] + spec.outlier_rad * a.sin()] } else { l });
        let m = Measurements {
            gyro_rad_s: Some(w),
            star_tracker_q_bn: Some(st_q),
            telescope_los_rad: telescope,
            commanded_torque: TorqueInput::held(applied),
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
        let nees = ev.dot(&f.covariance().fixed_view::<15, 15>(0, 0).into_owned().cholesky().unwrap().solve(&ev));
        out.push(Step {
            nees,
            torque_err: e[3],
            torque_true: tau,
            q_norm_err: (x.q_bn.norm() - 1.0).abs(),
            att_err: e[0],
            telescope_offered: telescope.is_some(),
            telescope_outlier: outlier,
            rejected: f.last_rejected(),
        });
        // A known command that roughly cancels the torque (keeping the star
        // in the field), then the truth moves on under the model.
        applied = -tau + Vector3::new(1e-8 * (k as f64 * 0.05).sin(), -5e-9, 2e-9) + normal3(&mut rng) * spec.jitter_nm;
        if spec.hold_pointing {
            // PD on the true pointing, ω_n = 0.05 rad/s, ζ = 0.7.
            let (wn, zeta) = (0.05, 0.7);
            let j = inertia();
            applied -= j * (wn * wn * attitude_error_rad(&q0, &s.q_bn) + 2.0 * zeta * wn * s.omega_b_rad_s);
        }
        if let Some((_, step)) = spec.torque_step.filter(|(at, _)| *at == k) {
            tau += step;
        }
        let sub = 100;
        let h = DT / sub as f64;
        let star_b = |q: &UnitQuaternion<f64>| q.inverse_transform_vector(&star_n);
        let mut mean_b = star_b(&s.q_bn) * (0.5 / sub as f64);
        for i in 0..sub {
            s = body.step(&s, &(applied + tau), h);
            mean_b += star_b(&s.q_bn) * (if i + 1 == sub { 0.5 } else { 1.0 } / sub as f64);
            // The filter's own process noises: rate, torque and torque rate.
            s.omega_b_rad_s += cfg.rate_noise_rad_s_per_rts * h.sqrt() * normal3(&mut rng);
            tau += tau_dot * h + cfg.torque_noise_nm_per_rts * h.sqrt() * normal3(&mut rng);
            tau_dot += cfg.torque_rate_noise_nm_s_per_rts * h.sqrt() * normal3(&mut rng);
        }
        exposure_mean_b = Some(mean_b);
    }
    out
}

/// χ² quantile by the Wilson–Hilferty approximation.
pub fn chi2_quantile(dof: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * dof);
    dof * (1.0 - a + z * a.sqrt()).powi(3)
}
