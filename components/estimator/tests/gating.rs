//! Guards the χ² innovation gate of the star tracker and the telescope:
//!
//! * a consistent filter on data drawn from its own model rejects good
//!   samples at the rate 1 − p (binomial 4σ band);
//! * 30″ outliers on 2 % of the telescope's 0.5″ samples are rejected, the
//!   gated estimate keeps the error of an outlier-free run, and an ungated
//!   filter (probability 1) is visibly pulled off;
//! * the thresholds are the χ² quantiles (closed form for 2 degrees of
//!   freedom, a quadrature of the density for 3), and the configuration
//!   rejects probabilities outside (0, 1] by key name.

mod common;
use common::{run_spec, RunSpec, Step};
use finepoint_estimator::{chi_square_threshold, Mekf, MekfConfig, SensorModel};
use finepoint_plant::constants::ARCSEC_RAD;
use nalgebra::Vector3;

const TICKS: usize = 2000;

fn spec(seed: u64, telescope_p: f64, star_tracker_p: f64) -> RunSpec {
    let mut s = RunSpec::new(seed, TICKS, Vector3::new(1e-7, -2e-7, 5e-8), 1, 1e-7);
    s.hold_pointing = true;
    s.cfg = MekfConfig {
        telescope_gate_probability: telescope_p,
        star_tracker_gate_probability: star_tracker_p,
        // The gate alone: no acquisition reset and its widened first minute
        // (tests/acquisition.rs guards those).
        acquisition_reset: false,
        ..Default::default()
    };
    s
}

/// `count` events out of `n` trials of probability `q` lie within 4σ.
fn assert_binomial(what: &str, count: usize, n: usize, q: f64) {
    let mean = n as f64 * q;
    let sd = (n as f64 * q * (1.0 - q)).sqrt();
    let (lo, hi) = (mean - 4.0 * sd, mean + 4.0 * sd);
    println!("{what}: {count} of {n} = {:.4} (expected {q:.4}, 4σ band [{lo:.0}, {hi:.0}])", count as f64 / n as f64);
    assert!((lo..=hi).contains(&(count as f64)), "{what}: {count} of {n} outside [{lo:.1}, {hi:.1}]");
}

#[test]
fn good_samples_are_rejected_at_one_minus_p() {
    let p = 0.99;
    let runs: Vec<Vec<Step>> = (0..5).map(|i| run_spec(&spec(300 + i, p, p))).collect();
    let steps = runs.iter().flatten();
    let offered = steps.clone().filter(|s| s.telescope_offered).count();
    let tel_rejected = steps.clone().filter(|s| s.rejected.telescope).count();
    // The star tracker is offered from the second step on (the first initialises).
    let st_offered = runs.iter().map(|r| r.len() - 1).sum::<usize>();
    let st_rejected = steps.filter(|s| s.rejected.star_tracker).count();
    assert!(offered > 9000, "the star must stay in the field: {offered} samples");
    assert_binomial("telescope false rejections", tel_rejected, offered, 1.0 - p);
    assert_binomial("star-tracker false rejections", st_rejected, st_offered, 1.0 - p);
}

/// RMS line-of-sight error after the first 100 s, rad.
fn los_rms(r: &[Step]) -> f64 {
    let tail = &r[100..];
    (tail.iter().map(|s| s.los_err().powi(2)).sum::<f64>() / tail.len() as f64).sqrt()
}

#[test]
fn telescope_outliers_are_rejected_and_do_not_pull_the_estimate() {
    let seeds = [400u64, 401, 402];
    let with_outliers = |p: f64, seed: u64| {
        let mut s = spec(seed, p, 0.999);
        s.outlier_probability = 0.02;
        s.outlier_rad = 30.0 * ARCSEC_RAD;
        run_spec(&s)
    };
    let (mut outliers, mut caught, mut ungated_rejections) = (0, 0, 0);
    let (mut clean2, mut gated2, mut ungated2) = (0.0, 0.0, 0.0);
    for seed in seeds {
        let clean = run_spec(&spec(seed, 0.999, 0.999));
        let gated = with_outliers(0.999, seed);
        let ungated = with_outliers(1.0, seed);
        outliers += gated.iter().filter(|s| s.telescope_outlier).count();
        caught += gated.iter().filter(|s| s.telescope_outlier && s.rejected.telescope).count();
        ungated_rejections += ungated.iter().filter(|s| s.rejected.telescope).count();
        clean2 += los_rms(&clean).powi(2);
        gated2 += los_rms(&gated).powi(2);
        ungated2 += los_rms(&ungated).powi(2);
    }
    let n = seeds.len() as f64;
    let (clean, gated, ungated) = ((clean2 / n).sqrt(), (gated2 / n).sqrt(), (ungated2 / n).sqrt());
    println!(
        "outliers {outliers}, rejected {caught}; LOS RMS clean {:.3}″, gated {:.3}″, ungated {:.3}″",
        clean / ARCSEC_RAD,
        gated / ARCSEC_RAD,
        ungated / ARCSEC_RAD
    );
    // 2 % of ≈ 6000 samples.
    assert!(outliers > 80, "{outliers} outliers");
    assert!(caught as f64 >= 0.99 * outliers as f64, "only {caught} of {outliers} outliers rejected");
    assert_eq!(ungated_rejections, 0, "probability 1 never rejects");
    assert!(gated < 1.1 * clean, "gated {gated:e} vs outlier-free {clean:e}");
    assert!(ungated > 3.0 * gated, "ungated {ungated:e} vs gated {gated:e}");
}

/// ∫₀ᵗ of the χ²₃ density √x e^(−x/2) / √(2π), by composite Simpson in
/// u = √x (integrand 2u² e^(−u²/2) / √(2π), smooth at 0).
fn chi2_3_cdf(t: f64) -> f64 {
    let n = 20_000;
    let b = t.sqrt();
    let h = b / n as f64;
    let g = |u: f64| 2.0 * u * u * (-0.5 * u * u).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let inner: f64 = (1..n).map(|i| g(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 }).sum();
    (g(0.0) + inner + g(b)) * h / 3.0
}

#[test]
fn thresholds_are_chi_square_quantiles() {
    let model = SensorModel::paper_default(common::inertia(), Vector3::x());
    for p in [0.5, 0.9, 0.99, 0.999, 0.999_999] {
        let cfg = MekfConfig { telescope_gate_probability: p, star_tracker_gate_probability: p, ..Default::default() };
        let g = Mekf::new(model.clone(), cfg, 1.0).unwrap().gate_thresholds();
        // k = 2: F(x) = 1 − e^(−x/2), so x = −2 ln(1 − p).
        let closed = -2.0 * (1.0 - p).ln();
        assert!((g.telescope_d2 / closed - 1.0).abs() < 1e-9, "p = {p}: {} vs {closed}", g.telescope_d2);
        // k = 3: the density integrates to p at the threshold.
        let f = chi2_3_cdf(g.star_tracker_d2);
        assert!((f - p).abs() < 1e-9, "p = {p}: F(χ²₃ threshold) = {f}");
    }
    let ungated = MekfConfig { telescope_gate_probability: 1.0, star_tracker_gate_probability: 1.0, ..Default::default() };
    let g = Mekf::new(model, ungated, 1.0).unwrap().gate_thresholds();
    assert_eq!((g.telescope_d2, g.star_tracker_d2), (f64::INFINITY, f64::INFINITY));
    assert_eq!(chi_square_threshold(0, 0.9), None);
}

#[test]
fn gate_probabilities_outside_zero_one_are_refused_by_name() {
    let model = SensorModel::paper_default(common::inertia(), Vector3::x());
    for bad in [0.0, -0.1, 1.000_001, f64::NAN, f64::INFINITY] {
        for key in ["telescope_gate_probability", "star_tracker_gate_probability"] {
            let mut cfg = MekfConfig::default();
            match key {
                "telescope_gate_probability" => cfg.telescope_gate_probability = bad,
                _ => cfg.star_tracker_gate_probability = bad,
            }
            let err = Mekf::new(model.clone(), cfg, 1.0).unwrap_err().to_string();
            assert!(err.contains(&format!("estimator.{key}")), "{bad}: {err}");
        }
    }
}
