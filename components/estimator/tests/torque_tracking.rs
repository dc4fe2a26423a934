//! The torque state is observable only through the dynamics: over the last
//! half of a 600-s run the estimated external torque's RMS error stays below
//! 20 % of the true torque's RMS (the torque here drifts as the filter's
//! own random-walk model), and a telescope that drops out every other tick
//! (samples flagged invalid) still leaves the filter converging.

mod common;
use nalgebra::Vector3;

fn tracking_ratio(telescope_every: usize) -> f64 {
    let r = common::run(7, 600, Vector3::new(2e-7, -1e-7, 1.5e-7), telescope_every, 1e-6);
    let half = &r[300..];
    let err: f64 = half.iter().map(|s| s.torque_err.norm_squared()).sum();
    let tru: f64 = half.iter().map(|s| s.torque_true.norm_squared()).sum();
    (err / tru).sqrt()
}

#[test]
fn estimated_torque_tracks_truth() {
    let ratio = tracking_ratio(1);
    assert!(ratio < 0.2, "{:.1} %", 100.0 * ratio);
}

#[test]
fn invalid_telescope_samples_are_skipped() {
    let ratio = tracking_ratio(2);
    assert!(ratio < 0.2, "{:.1} %", 100.0 * ratio);
}
