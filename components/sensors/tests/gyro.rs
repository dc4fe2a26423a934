//! Gyro noise statistics against the Farrenkopf model: the white rate noise
//! variance σ_v²/Δt, the bias random-walk increment variance σ_u²Δt, and the
//! Allan variance σ_v²/τ + σ_u²τ/3 — each within its sampling error.

use finepoint_sensors::gyro::{Gyro, GyroConfig, DEG_PER_RTHR_TO_RAD_PER_RTS};
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn presets_convert_units() {
    let nav = GyroConfig::default();
    assert!((nav.sigma_v_rad_per_rts() - 0.0035 * std::f64::consts::PI / 180.0 / 60.0).abs() < 1e-20);
    assert!((GyroConfig::mems().sigma_v_rad_per_rts() / nav.sigma_v_rad_per_rts() - 0.15 / 0.0035).abs() < 1e-9);
    let b = nav.initial_bias_rad_s();
    assert!((b.x - 0.1f64.to_radians() / 3600.0).abs() < 1e-20);
}

#[test]
fn white_noise_and_bias_walk_variances() {
    let (sv, su, dt) = (1e-4, 1e-6, 0.1);
    let mut g = Gyro::from_values(sv, su, Vector3::zeros());
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let n = 100_000;
    let (mut e2, mut db2) = (0.0, 0.0);
    for _ in 0..n {
        let b0 = g.bias_rad_s();
        let w = g.sample(&Vector3::zeros(), dt, &mut rng);
        let b1 = g.bias_rad_s();
        // Output minus the mean bias is the white part.
        e2 += (w - 0.5 * (b0 + b1)).norm_squared();
        db2 += (b1 - b0).norm_squared();
    }
    let dof = 3.0 * n as f64;
    let white = e2 / dof;
    let walk = db2 / dof;
    let white_expect = sv * sv / dt + su * su * dt / 12.0;
    let walk_expect = su * su * dt;
    // A variance estimate from k samples has relative sd √(2/k).
    let tol = 5.0 * (2.0 / dof).sqrt();
    assert!((white / white_expect - 1.0).abs() < tol, "white {white} vs {white_expect}");
    assert!((walk / walk_expect - 1.0).abs() < tol, "walk {walk} vs {walk_expect}");
}

fn allan_variance(samples: &[Vector3<f64>], m: usize) -> (f64, usize) {
    let clusters: Vec<Vector3<f64>> = samples.chunks_exact(m).map(|c| c.iter().sum::<Vector3<f64>>() / m as f64).collect();
    let diffs: Vec<f64> = clusters.windows(2).map(|w| (w[1] - w[0]).norm_squared()).collect();
    (0.5 * diffs.iter().sum::<f64>() / (3.0 * diffs.len() as f64), 3 * diffs.len())
}

#[test]
fn allan_variance_matches_arw_and_rrw() {
    // σ_u inflated so the rate-random-walk branch shows within the run.
    let (sv, su, dt) = (1e-4, 1e-6, 1.0);
    let mut g = Gyro::from_values(sv, su, Vector3::zeros());
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let samples: Vec<Vector3<f64>> = (0..300_000).map(|_| g.sample(&Vector3::zeros(), dt, &mut rng)).collect();
    for m in [1usize, 10, 100, 1000] {
        let tau = m as f64 * dt;
        let (avar, k) = allan_variance(&samples, m);
        let expect = sv * sv / tau + su * su * tau / 3.0;
        let tol = 5.0 / ((k as f64) / 2.0).sqrt();
        assert!((avar / expect - 1.0).abs() < tol.max(0.02), "τ = {tau}: AVAR {avar:e} vs {expect:e} (tol {tol})");
    }
    // The navigation-grade preset converts to the expected ARW.
    assert!((GyroConfig::default().sigma_v_rad_per_rts() / (0.0035 * DEG_PER_RTHR_TO_RAD_PER_RTS) - 1.0).abs() < 1e-12);
}
