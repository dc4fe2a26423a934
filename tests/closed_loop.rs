//! The closed loop against the study's anchors (PHYSICS.md): paper-demo
//! beats 0.39″ RMS line of sight (with per-axis 0.5″ sensing, harsher than
//! the study's 0.5″ total); the 85 mm sensing budget settles near its
//! 0.0204″ limit; a 2° slew never commands beyond the limit, settles below
//! 1″ and solves ≥ 99 % of its QPs; the estimated disturbance tracks the
//! true one; the same scenario and seed give the same digest twice.

use finepoint_runtime::commands::run::{execute, Collected, Transport};
use finepoint_runtime::scenario::load_scenario;
use finepoint_runtime::scheduler::Mode;
use std::path::Path;

fn run(name: &str) -> Collected {
    let scn = load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs").join(format!("{name}.toml"))).unwrap();
    execute(&scn, &Transport::Inproc, Mode::Lockstep).unwrap()
}

#[test]
fn paper_demo_beats_the_study_and_is_repeatable() {
    let a = run("paper-demo");
    let s = &a.summary;
    assert_eq!(s.ticks, 600);
    assert!(s.rms_los_arcsec < 0.39, "RMS LOS {}″", s.rms_los_arcsec);
    assert_eq!(s.mpc.solved, 600);
    // A consistent 15-state filter has mean NEES 15.
    assert!((10.0..22.0).contains(&s.estimator.nees_mean), "NEES {}", s.estimator.nees_mean);
    let b = run("paper-demo");
    assert_eq!(a.summary.digest, b.summary.digest);
    assert_eq!(a.summary.rms_los_arcsec.to_bits(), b.summary.rms_los_arcsec.to_bits());
}

#[test]
fn estimated_disturbance_tracks_the_true_torque() {
    let o = run("paper-demo");
    let half = &o.records[o.records.len() / 2..];
    let (mut err2, mut true2) = (0.0, 0.0);
    for r in half {
        let est = nalgebra::Vector3::from(r.estimate.torque_b_nm);
        err2 += (r.truth.disturbance_b_nm - est).norm_squared();
        true2 += r.truth.disturbance_b_nm.norm_squared();
    }
    let ratio = (err2 / true2).sqrt();
    assert!(true2 > 0.0 && ratio < 0.2, "RMS torque error is {:.1} % of the true RMS", 100.0 * ratio);
}

#[test]
fn fine_guidance_85mm_settles_near_the_sensing_limit() {
    let s = run("fine-guidance-85mm").run.summary;
    assert!(s.rms_los_settled_arcsec < 0.05, "settled RMS LOS {}″", s.rms_los_settled_arcsec);
}

#[test]
fn slew_respects_the_limit_settles_and_solves() {
    let o = run("slew");
    let limit = o.scenario.actuator.ideal_torque_limit_nm();
    let saturated = o.records.iter().filter(|r| r.command.torque_b_nm.iter().any(|u| u.abs() >= limit * (1.0 - 1e-9))).count();
    assert!(saturated >= 2, "limit reached on {saturated} ticks");
    assert!(o.records.iter().all(|r| r.command.torque_b_nm.iter().all(|u| u.abs() <= limit)));
    // The star starts outside the field: those samples are flagged invalid.
    assert_eq!(o.records[0].sample.telescope_valid, 0);
    let after: Vec<f64> = o.metrics.iter().skip(60).map(|m| m.los_err_rad / finepoint_plant::constants::ARCSEC_RAD).collect();
    assert!(after.iter().all(|e| *e < 1.0), "max settled LOS error {}″", after.iter().cloned().fold(0.0, f64::max));
    let m = &o.summary.mpc;
    assert!(m.solved as f64 >= 0.99 * o.summary.ticks as f64, "solved {} of {}", m.solved, o.summary.ticks);
}

#[test]
fn lqr_baseline_runs_without_a_solver() {
    let s = run("lqr-baseline").run.summary;
    assert_eq!(s.controller, "lqr");
    assert_eq!(s.mpc.solved + s.mpc.almost_solved + s.mpc.fallbacks, 0);
    assert!(s.rms_los_arcsec < 0.39);
}
