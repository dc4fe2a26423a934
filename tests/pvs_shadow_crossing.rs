//! pointing-vs-sensing at 1.4e-3″ total sensing, the shipped campaign's
//! trial 20 (two trials per level): its measured window crosses a shadow
//! boundary, and the penumbra's solar-torque ramp used to make the MEKF's
//! χ² gate reject the 1e-3″ telescope samples in runs (21 rejections, the
//! line of sight drifting to 0.25″ between the gate's recoveries: RMS
//! 0.0275″, 19.9× the sensing error). With the gate's disturbance-jump
//! hypothesis the samples are fused and the trial points at ≈ 1.5× the
//! sensing error with no rejection — the level's floor of today's loop
//! (docs/pointing-vs-sensing.md).
//!
//! Trial 120 (five trials per level, 5.4e-2″): a 353 km perigee, where the
//! drag torque (≈ 3e-7 N·m) turns its rate by ≈ 5e-10 N·m/s within seconds
//! (Harris–Priester's density changes slope at its table heights). With a
//! 1e-8 N·m jump hypothesis the filter kept the stale torque rate, the
//! controller fed it forward and the line of sight ran 2″ off: 30
//! rejections, 5.4× the sensing error. The default, 3e-8, covers it.

use std::path::Path;
use std::process::Command;

/// Trial `index` of the shipped sweep at `trials` per level, rerun alone
/// over direct calls: its trials.jsonl line.
fn rerun_trial(trials: &str, index: u64) -> serde_json::Value {
    let campaign = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/campaigns/pointing-vs-sensing.toml");
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let k = index.to_string();
    let o = Command::new(env!("CARGO_BIN_EXE_finepoint"))
        .args(["campaign", campaign.to_str().unwrap(), "--trials", trials, "--trial", &k, "--transport", "direct", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = std::fs::read_to_string(out.join("trials.jsonl")).unwrap();
    let t: serde_json::Value = serde_json::from_str(line.lines().next().unwrap()).unwrap();
    assert_eq!(t["index"], index);
    t
}

#[test]
fn a_shadow_crossing_does_not_lock_the_fine_telescope_out() {
    let t = rerun_trial("2", 20);
    let total = t["sensing_per_axis_arcsec"].as_f64().unwrap() * 2f64.sqrt();
    assert!((total - 1e-4 * 1.3f64.powi(10)).abs() < 1e-12, "level {total}″");
    let m = &t["metrics"];
    assert_eq!(m["telescope_rejected"], 0, "{m}");
    let rms = m["rms_los_arcsec"].as_f64().unwrap();
    assert!(rms <= 2.0 * total, "RMS pointing {rms}″ at total sensing {total}″: {m}");
}

#[test]
fn a_drag_torque_kink_at_a_low_perigee_does_not_lock_the_fine_telescope_out() {
    let t = rerun_trial("5", 120);
    let total = t["sensing_per_axis_arcsec"].as_f64().unwrap() * 2f64.sqrt();
    assert!((total - 1e-4 * 1.3f64.powi(24)).abs() < 1e-12, "level {total}″");
    let perigee_km = {
        let o = &t["dispersed"]["orbit"];
        o["semi_major_axis_km"].as_f64().unwrap() * (1.0 - o["eccentricity"].as_f64().unwrap()) - 6378.1363
    };
    assert!(perigee_km < 360.0, "the trial's perigee is {perigee_km} km: not the low-perigee case");
    let m = &t["metrics"];
    assert!(m["telescope_rejected"].as_u64().unwrap() <= 1, "{m}");
    let rms = m["rms_los_arcsec"].as_f64().unwrap();
    assert!(rms <= 1.2 * total, "RMS pointing {rms}″ at total sensing {total}″: {m}");
}
