//! Guards the acquisition reset (`MekfConfig::acquisition_reset`): the
//! first valid telescope sample sets the line of sight from the telescope
//! alone — the knowledge error is then the telescope's noise (its
//! χ² statistics over many draws, and the covariance σ²_tel), not the star
//! tracker's 10″ — and after a loss of the guide star a returning sample
//! that the gate would reject is taken as a new acquisition.

mod common;
use common::{chi2_quantile, inertia};
use finepoint_estimator::{Measurements, Mekf, MekfConfig, SensorModel, TorqueInput};
use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::frames::{attitude_error_rad, quat_from_rotation_vector};
use finepoint_sensors::noise::normal3;
use nalgebra::{UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const SIGMA_TEL: f64 = 0.01 * ARCSEC_RAD;

fn star_n() -> Vector3<f64> {
    Vector3::new(0.3, 0.9, 0.3).normalize()
}

fn filter(cfg: MekfConfig) -> Mekf {
    let mut model = SensorModel::paper_default(inertia(), star_n());
    model.telescope_sigma_rad = SIGMA_TEL;
    Mekf::new(model, cfg, 1.0).unwrap()
}

/// The telescope's two angles of the star for attitude `q_bn`, with noise.
fn telescope(q_bn: &UnitQuaternion<f64>, rng: &mut ChaCha8Rng) -> [f64; 2] {
    let s = q_bn.inverse_transform_vector(&star_n());
    let n = normal3(rng) * SIGMA_TEL;
    [s.y.atan2(s.x) + n.x, s.z.atan2(s.x) + n.y]
}

/// A star-tracker sample: 10″ across, 60″ about the tracker's boresight (z).
fn star_tracker(q_bn: &UnitQuaternion<f64>, rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    let v = normal3(rng).component_mul(&Vector3::new(10.0, 10.0, 60.0)) * ARCSEC_RAD;
    q_bn * quat_from_rotation_vector(&v)
}

fn sample(q_bn: &UnitQuaternion<f64>, telescope_los: Option<[f64; 2]>, rng: &mut ChaCha8Rng) -> Measurements {
    Measurements {
        gyro_rad_s: Some(normal3(rng) * 1e-7),
        star_tracker_q_bn: Some(star_tracker(q_bn, rng)),
        telescope_los_rad: telescope_los,
        commanded_torque: TorqueInput::held(Vector3::zeros()),
    }
}

#[test]
fn first_sample_sets_the_line_of_sight_to_telescope_noise() {
    let q_true = UnitQuaternion::rotation_between(&Vector3::x(), &star_n()).unwrap();
    let runs = 400;
    let (mut sum_sq, mut within_3_sigma) = (0.0, 0);
    for seed in 0..runs {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut f = filter(MekfConfig::default());
        let tel = telescope(&q_true, &mut rng);
        let m = sample(&q_true, Some(tel), &mut rng);
        f.step(&m).unwrap();
        assert_eq!(f.acquisition_resets(), 1);
        // The cross-boresight variance is the telescope's σ², plus the
        // roll's leak: the star sits off the estimated boresight by the
        // tracker's error about z (1σ 60″ = 2.9e-4 rad, up to ≈ 3σ here), so
        // 10″ of roll moves the line of sight by up to 8.7e-4 · 10″ ≈ 0.009″,
        // i.e. up to ≈ 0.8 σ² more.
        let p = f.covariance();
        for i in [1, 2] {
            let ratio = p[(i, i)] / (SIGMA_TEL * SIGMA_TEL);
            assert!((1.0..2.0).contains(&ratio), "P[{i}{i}] = {ratio} σ²");
        }
        let e = attitude_error_rad(&f.estimate().q_bn, &q_true) / SIGMA_TEL;
        sum_sq += e.y * e.y + e.z * e.z;
        within_3_sigma += usize::from(e.y.abs() <= 3.0 && e.z.abs() <= 3.0);
    }
    // Σ (e/σ)² over 2·runs draws is χ² with 2·runs degrees of freedom.
    let dof = 2.0 * runs as f64;
    let (lo, hi) = (chi2_quantile(dof, -3.0), chi2_quantile(dof, 3.0));
    assert!((lo..=hi).contains(&sum_sq), "Σ(e/σ)² = {sum_sq:.1} outside [{lo:.1}, {hi:.1}]");
    // P(|e| ≤ 3σ on both axes) = 0.9946; allow a little sampling slack.
    assert!(within_3_sigma as f64 >= 0.985 * runs as f64, "{within_3_sigma} of {runs} within 3σ");
}

/// Fine lock for 20 s, then the telescope is gone for 15 s while the truth
/// turns 5″ about y unseen by the gyro; returns the filter, the truth and
/// the generator, before the star returns.
fn lose_the_star(cfg: MekfConfig) -> (Mekf, UnitQuaternion<f64>, ChaCha8Rng) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut q_true = UnitQuaternion::rotation_between(&Vector3::x(), &star_n()).unwrap();
    let mut f = filter(cfg);
    for k in 0..35 {
        let tel = (k < 20).then(|| telescope(&q_true, &mut rng));
        f.step(&sample(&q_true, tel, &mut rng)).unwrap();
        if k == 25 {
            q_true *= quat_from_rotation_vector(&Vector3::new(0.0, 5.0 * ARCSEC_RAD, 0.0));
        }
    }
    (f, q_true, rng)
}

#[test]
fn a_returning_star_is_acquired_again() {
    let (mut f, q_true, mut rng) = lose_the_star(MekfConfig::default());
    assert_eq!(f.acquisition_resets(), 1);
    let tel = telescope(&q_true, &mut rng);
    f.step(&sample(&q_true, Some(tel), &mut rng)).unwrap();
    assert_eq!(f.acquisition_resets(), 2);
    assert!(!f.last_rejected().telescope);
    // The sample is an exposure mean, so the end-of-period line of sight
    // also carries T/2 of the rate's uncertainty: the filter's variance is
    // σ²_tel + (T/2)² P_ω; the error is within 3 of its σ, and that σ is
    // still telescope class (≪ the 5″ jump and the star tracker's 10″).
    let p = f.covariance();
    let e = attitude_error_rad(&f.estimate().q_bn, &q_true);
    for i in [1, 2] {
        let sigma = p[(i, i)].sqrt();
        assert!(e[i].abs() <= 3.0 * sigma, "axis {i}: error {:.4}″, σ {:.4}″", e[i] / ARCSEC_RAD, sigma / ARCSEC_RAD);
        assert!(sigma < 0.5 * ARCSEC_RAD, "axis {i}: σ {:.4}″", sigma / ARCSEC_RAD);
    }

    // Without the reset the same sample is 5″ from a filter that believes
    // itself within ≈1″: the gate rejects it, the line of sight stays off.
    let (mut f, q_true, mut rng) = lose_the_star(MekfConfig { acquisition_reset: false, ..MekfConfig::default() });
    let tel = telescope(&q_true, &mut rng);
    f.step(&sample(&q_true, Some(tel), &mut rng)).unwrap();
    assert!(f.last_rejected().telescope);
    let e = attitude_error_rad(&f.estimate().q_bn, &q_true);
    assert!(e.y.hypot(e.z) > 3.0 * ARCSEC_RAD);
}

/// The step after acquisition, with the telescope `offset_arcsec` off the
/// truth in pitch: was that sample rejected?
fn second_sample_rejected(cfg: MekfConfig, offset_arcsec: f64) -> bool {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let q_true = UnitQuaternion::rotation_between(&Vector3::x(), &star_n()).unwrap();
    let mut f = filter(cfg);
    let tel = telescope(&q_true, &mut rng);
    f.step(&sample(&q_true, Some(tel), &mut rng)).unwrap();
    let [y, z] = telescope(&q_true, &mut rng);
    f.step(&sample(&q_true, Some([y, z + offset_arcsec * ARCSEC_RAD]), &mut rng)).unwrap();
    f.last_rejected().telescope
}

#[test]
fn the_acquisition_window_widens_the_gate_but_still_rejects_outliers() {
    // 2″ is ≈ 7σ of the filter's one-second prediction (gyro-class rate):
    // the plain gate rejects it, the acquisition window's 1″ floor does not.
    assert!(!second_sample_rejected(MekfConfig::default(), 2.0));
    assert!(second_sample_rejected(MekfConfig { acquisition_window_s: 0.0, ..MekfConfig::default() }, 2.0));
    // A 30″ outlier is 30σ of the floor: rejected in the window too.
    assert!(second_sample_rejected(MekfConfig::default(), 30.0));
}
