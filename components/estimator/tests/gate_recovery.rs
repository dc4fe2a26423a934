//! Lock-out recovery of the χ² gate: a telescope mounted 60″ off where the
//! filter believes (a misalignment it does not know) disagrees with the
//! star tracker by 6σ of the tracker. Without recovery the gate rejects the
//! telescope on every step and the filter stays on the 10″ tracker for
//! good; with `gate_recovery_after = 10` a sample is fused after ten
//! rejections in a row, and the filter moves to the 0.5″ telescope.

use finepoint_estimator::{Measurements, Mekf, MekfConfig, SensorModel, TorqueInput};
use finepoint_plant::constants::ARCSEC_RAD;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The pitch of the estimated line of sight to the guide star (+x), arcsec:
/// about body y, across the tracker's −z boresight (10″ there, 60″ in roll).
fn run(recover_after: u32) -> (f64, finepoint_estimator::Rejections) {
    let j = Matrix3::from_diagonal(&Vector3::new(0.041667, 0.083333, 0.108333));
    // The gate alone: an acquisition reset would take the first telescope
    // sample whatever the tracker says (tests/acquisition.rs guards that).
    let cfg = MekfConfig { gate_recovery_after: recover_after, acquisition_reset: false, ..Default::default() };
    let mut f = Mekf::new(SensorModel::paper_default(j, Vector3::x()), cfg, 1.0).unwrap();
    let m = Measurements {
        gyro_rad_s: Some(Vector3::zeros()),
        star_tracker_q_bn: Some(UnitQuaternion::identity()),
        telescope_los_rad: Some([0.0, 60.0 * ARCSEC_RAD]),
        commanded_torque: TorqueInput::held(Vector3::zeros()),
    };
    for _ in 0..200 {
        f.step(&m).unwrap();
    }
    let s = f.estimate().q_bn.inverse_transform_vector(&Vector3::x());
    (s.z.atan2(s.x) / ARCSEC_RAD, f.rejections())
}

#[test]
fn persistent_disagreement_is_recovered_from() {
    let (pitch_locked, r_locked) = run(0);
    println!("no recovery: pitch {pitch_locked:.2}″, {r_locked:?}");
    assert_eq!(r_locked.telescope, 200, "locked out: every telescope sample rejected");
    assert_eq!(r_locked.recovered, 0);
    assert!(pitch_locked.abs() < 5.0, "stays on the tracker: {pitch_locked}″");
    let (pitch, r) = run(10);
    println!("recovery after 10: pitch {pitch:.2}″, {r:?}");
    assert!(r.recovered > 0);
    assert!(r.telescope < 200);
    // Weighted by precision the telescope (0.5″) dominates the tracker (10″).
    assert!((pitch - 60.0).abs() < 10.0, "moved to the telescope: {pitch}″");
}
