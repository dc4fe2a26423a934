//! Why pointing does not stay below the sensing error at the bottom of the
//! study's sweep, and that the loop reaches what its estimator's model
//! predicts everywhere else (issue 13, "RMS pointing at or below the total
//! sensing error over 1e-3…3″").
//!
//! The command for [t_k, t_k+1) is computed from the samples up to t_k, so
//! the true line of sight at t_k+1 is off the aim by the estimator's
//! one-step prediction error. Its steady state under the filter's own
//! model is a closed form, computed here independently of the filter code:
//! per line-of-sight axis the chain θ ← ω ← τ ← τ̇ (J the nominal principal
//! moment, PHYSICS.md), white noise on ω, τ and τ̇ with the estimator's
//! default densities, the gyro as a rate measurement (navigation-grade
//! σ_v²/T), and the telescope sample as the mean of θ over its 1 s
//! exposure (H = [1, −T/2, T²/6J, −T³/24J]), iterated as a Riccati
//! recursion to its fixed point. This is the *modelled* prediction σ, a
//! predictor of the loop's floor, not a strict bound (the true torque is
//! smoother than the random walk the filter assumes for consistency over
//! the dispersion, NEES ≈ 15; smaller densities made the measured pointing
//! worse). It exceeds the per-axis sensing σ below ≈ 8.2e-3″ total, so
//! pointing ≤ sensing is out of reach there for this estimator. The test
//! checks both halves: the modelled σ (> 1.2 σ at 1e-3″ total), and that
//! the campaign's mean RMS pointing tracks it over 1e-3…3″ — a loop that
//! lost accuracy anywhere (estimator, controller, plant coupling) leaves
//! the band.

use nalgebra::{Matrix4, RowVector4, Vector4};
use std::path::Path;
mod campaign_common;
use campaign_common::*;

const ARCSEC_RAD: f64 = 4.848_136_811_095_36e-6;

/// Steady one-step prediction σ of θ over the per-axis σ of the sample
/// (`gyro_var`: the gyro's rate variance per sample, rad²/s²).
fn prediction_over_sigma(sigma_rad: f64, j_kg_m2: f64, q: [f64; 3], gyro_var: f64) -> f64 {
    let t = 1.0;
    let mut a = Matrix4::zeros();
    (a[(0, 1)], a[(1, 2)], a[(2, 3)]) = (1.0, 1.0 / j_kg_m2, 1.0);
    // A is nilpotent (A⁴ = 0): Φ(s) = I + As + A²s²/2 + A³s³/6 exactly.
    let phi = |s: f64| Matrix4::identity() + a * s + a * a * (s * s / 2.0) + a * a * a * (s.powi(3) / 6.0);
    let qc = Matrix4::from_diagonal(&Vector4::new(0.0, q[0], q[1], q[2]));
    // Q_d = ∫₀ᵀ Φ(s) Q_c Φ(s)ᵀ ds by Simpson's rule (a degree-6 polynomial:
    // not exact, but with 600 intervals its error is ~1e-14 relative).
    let n = 600;
    let h = t / n as f64;
    let mut qd = Matrix4::zeros();
    for i in 0..=n {
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let p = phi(i as f64 * h);
        qd += p * qc * p.transpose() * (w * h / 3.0);
    }
    let f = phi(t);
    let hrow = RowVector4::new(1.0, -t / 2.0, t * t / (6.0 * j_kg_m2), -t.powi(3) / (24.0 * j_kg_m2));
    let r = sigma_rad * sigma_rad;
    let mut p = Matrix4::from_diagonal(&Vector4::new(1e-10, 1e-12, 1e-12, 1e-18));
    let mut prior = p;
    for _ in 0..5000 {
        prior = f * p * f.transpose() + qd;
        p = prior;
        for (row, var) in [(RowVector4::new(0.0, 1.0, 0.0, 0.0), gyro_var), (hrow, r)] {
            let s = (row * p * row.transpose())[(0, 0)] + var;
            let k = p * row.transpose() / s;
            p = (Matrix4::identity() - k * row) * p;
            p = 0.5 * (p + p.transpose());
        }
    }
    prior[(0, 0)].sqrt() / sigma_rad
}

/// The limit for the two line-of-sight axes (body y and z) at a total sensing error.
fn limit(total_arcsec: f64) -> f64 {
    let d = finepoint_estimator::MekfConfig::default();
    let q = [d.rate_noise_rad_s_per_rts.powi(2), d.torque_noise_nm_per_rts.powi(2), d.torque_rate_noise_nm_s_per_rts.powi(2)];
    let sigma = total_arcsec / 2f64.sqrt() * ARCSEC_RAD;
    // The navigation gyro of PHYSICS.md: σ_v = 0.0035 °/√h, sampled at 1 Hz.
    let sigma_v = 0.0035f64.to_radians() / 60.0;
    let gyro_var = sigma_v * sigma_v / 1.0;
    // Nominal principal moments about y and z (PHYSICS.md: the uniform 6U box).
    let (py, pz) = (prediction_over_sigma(sigma, 0.083333, q, gyro_var), prediction_over_sigma(sigma, 0.108333, q, gyro_var));
    (0.5 * (py * py + pz * pz)).sqrt()
}

#[test]
fn pointing_tracks_the_estimators_one_step_prediction_limit() {
    let shipped = repo("configs/campaigns/pointing-vs-sensing.toml");
    let v: toml::Value = toml::from_str(&std::fs::read_to_string(&shipped).unwrap()).unwrap();
    let totals = [1.06e-3, 2.33e-3, 5.12e-3, 1.13e-2, 5.43e-2, 0.2, 1.0, 3.0];
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_at_totals(v, &totals, 2, tmp.path());
    let out: &Path = &tmp.path().join("out");
    let o = run_campaign(&file, out, &["--transport", "direct"]);
    assert!(o.status.success(), "{}", text(&o));
    let s = summary_without_throughput(out);
    let mut table = String::new();
    let mut rows = Vec::new();
    for (l, total) in s["levels"].as_array().unwrap().iter().zip(totals) {
        let mean = l["rms_los_arcsec"]["mean"].as_f64().unwrap() / total;
        let lim = limit(total);
        table += &format!(
            "total {total:.3e}″: mean pointing / sensing {mean:.2}, modelled prediction σ / sensing σ {lim:.2}, ratio {:.2}\n",
            mean / lim
        );
        rows.push((total, mean, lim));
    }
    // Where the modelled σ crosses the sensing σ (bisection in log total).
    let (mut lo, mut hi) = (1e-3f64, 3e-2f64);
    for _ in 0..40 {
        let mid = (lo * hi).sqrt();
        if limit(mid) > 1.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    table += &format!("modelled prediction σ = sensing σ at {:.2e}″ total\n", lo);
    eprint!("{table}");
    // The study's Fig. 8 crosses sensing near 5e-3″; the model's crossing
    // moves with the torque-rate density (5.8e-3″ at 3e-12, 8.2e-3″ at the
    // 5e-12 default), so the window is the study's order of magnitude.
    assert!((4.0e-3..1.2e-2).contains(&lo), "{table}");
    // The modelled σ itself: above the sensing error at the bottom, well below it at the top.
    assert!(rows[0].2 > 1.2, "{table}");
    assert!(rows[7].2 < 0.6, "{table}");
    for (total, mean, lim) in rows {
        assert!(
            mean > 0.7 * lim && mean < 1.25 * lim,
            "at {total}″ the mean pointing is {mean}× sensing, the modelled prediction {lim}×:\n{table}"
        );
    }
}
