//! Guards filter consistency: over a seeded Monte Carlo of 50 runs against a
//! truth drawn from the filter's own model, the run-averaged 15-state NEES
//! at each checked instant lies in the two-sided 95 % χ² band
//! [χ²₀.₀₂₅(15M)/M, χ²₀.₉₇₅(15M)/M]; the quaternion stays unit.

mod common;
use common::{chi2_quantile, run};
use nalgebra::Vector3;

#[test]
fn nees_is_in_the_chi_square_band() {
    let runs = 50;
    let ticks = 600;
    let all: Vec<Vec<common::Step>> = (0..runs).map(|i| run(1000 + i, ticks, Vector3::new(1e-7, -2e-7, 5e-8), 1, 1e-6)).collect();
    let m = runs as f64;
    let (lo, hi) = (chi2_quantile(15.0 * m, -1.959964) / m, chi2_quantile(15.0 * m, 1.959964) / m);
    let mut outside = Vec::new();
    for k in (60..ticks).step_by(60) {
        let mean = all.iter().map(|r| r[k].nees).sum::<f64>() / m;
        if !(lo..=hi).contains(&mean) {
            outside.push((k, mean));
        }
    }
    assert!(all.iter().flatten().all(|s| s.q_norm_err < 1e-12));
    assert!(outside.is_empty(), "band [{lo:.2}, {hi:.2}], outside at {outside:?}");
}
