//! The flight side holds under the uncertainty real spacecraft have
//! (issue 20):
//! * products of inertia the flight model does not know (the true principal
//!   frame turned 20°) leave the fine telescope fused and the pointing at
//!   sensing level — because the estimator carries the inertia error as
//!   states sized from the stated belief: with the belief set to zero the
//!   same truth loses the loop (the mutation this test names);
//! * a reaction-wheel run starts inside the wheels' imbalance jitter: the
//!   first second does not kick the line of sight (an abrupt start of the
//!   imbalance loads injected ≈ 10″/s of drift, 11.7″ at tick 1).

use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_runtime::commands::run::{execute, Collected, Transport};
use finepoint_runtime::scenario::{load_scenario, Scenario};
use finepoint_runtime::scheduler::Mode;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use std::path::Path;

fn scenario(name: &str) -> Scenario {
    load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs").join(format!("{name}.toml"))).unwrap()
}

fn run(scn: &Scenario) -> Collected {
    execute(scn, &Transport::Inproc, Mode::Lockstep).unwrap_or_else(|e| panic!("{}: {e}", scn.name))
}

/// fine-guidance-85mm (0.0204″ per axis) on a body whose principal frame is
/// turned 20° about y and whose roll moment is 10 % high; the flight model
/// stays nominal (diagonal).
fn turned_truth() -> Scenario {
    let mut scn = scenario("fine-guidance-85mm");
    scn.clock.duration_s = 300.0;
    let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 20f64.to_radians(), 0.0)).to_rotation_matrix().into_inner();
    let j = r * Matrix3::from_diagonal(&Vector3::new(0.041667 * 1.1, 0.083333, 0.108333)) * r.transpose();
    let j = 0.5 * (j + j.transpose());
    scn.true_spacecraft.inertia_kg_m2 = Some([0, 1, 2].map(|i| [j[(i, 0)], j[(i, 1)], j[(i, 2)]]));
    scn
}

#[test]
fn unknown_products_of_inertia_keep_the_telescope_fused() {
    let scn = turned_truth();
    let total_sensing_arcsec = 0.0204 * 2f64.sqrt();
    let o = run(&scn);
    let rejected = o.summary.estimator.rejected.telescope;
    assert!(rejected <= 3, "{rejected} telescope samples rejected of 300");
    // Settled (after 60 s): within twice the total sensing error.
    let settled: Vec<f64> = o.metrics.iter().skip(60).map(|m| m.los_err_rad / ARCSEC_RAD).collect();
    let rms = (settled.iter().map(|e| e * e).sum::<f64>() / settled.len() as f64).sqrt();
    assert!(rms < 2.0 * total_sensing_arcsec, "settled RMS {rms:.4}″");
    // The same truth with a flight side that believes its inertia exact.
    let mut blind = scn.clone();
    blind.flight_model.inertia_uncertainty_pct = 0.0;
    blind.flight_model.inertia_uncertainty_deg = 0.0;
    let b = run(&blind);
    let settled: Vec<f64> = b.metrics.iter().skip(60).map(|m| m.los_err_rad / ARCSEC_RAD).collect();
    let blind_rms = (settled.iter().map(|e| e * e).sum::<f64>() / settled.len() as f64).sqrt();
    // It misses the bound the robust flight side meets (measured 0.089″).
    assert!(blind_rms > 2.0 * total_sensing_arcsec, "belief 0: {blind_rms:.4}″ against {rms:.4}″");
}

#[test]
fn a_wheel_run_starts_inside_the_imbalance_jitter() {
    let mut scn = scenario("reaction-wheels");
    scn.clock.duration_s = 10.0;
    let o = run(&scn);
    // The initial error is 1″ per axis (1.41″ line of sight); the jitter's
    // own amplitude is ≈ 0.1″.
    let worst = o.metrics.iter().map(|m| m.los_err_rad / ARCSEC_RAD).fold(0.0, f64::max);
    assert!(worst < 3.0, "largest line-of-sight error in the first 10 s: {worst:.2}″");
}
