//! pointing-vs-sensing with the campaign seed 1, trial 63 (0.34″ total
//! sensing, a 360 km perigee): at tick 294 the true torque's rate turns by
//! ≈ 6.4e-10 N·m/s within a tick, which fails no single χ² gate at first.
//! Without the slow-drift test (`estimator.drift_window = 0`) the filter
//! followed too slowly, the gate locked the telescope out 16 ticks later
//! and the line of sight ran 4″ off (0.83″ RMS, 33 rejections); with it the
//! trial points below its sensing error (0.216″, 2 rejections). The test runs
//! both, so it fails if the drift test stops mattering.

use std::path::Path;
use std::process::Command;

/// Trial 63 of pointing-vs-sensing under campaign seed 1, with `set`.
fn trial_63(set: &[&str]) -> serde_json::Value {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("configs/campaigns/pointing-vs-sensing.toml")).unwrap();
    let scenario = root.join("configs/paper-demo.toml");
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("seed = ") {
                "seed = 1".to_string()
            } else if l.starts_with("scenario = ") {
                format!("scenario = {:?}", scenario.to_str().unwrap())
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("pvs-seed1.toml");
    std::fs::write(&file, text).unwrap();
    let out = tmp.path().join("out");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_finepoint"));
    cmd.args(["campaign", file.to_str().unwrap(), "--trial", "63", "--transport", "direct", "--out"]).arg(&out);
    for s in set {
        cmd.args(["--set", s]);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = std::fs::read_to_string(out.join("trials.jsonl")).unwrap();
    serde_json::from_str(line.lines().next().unwrap()).unwrap()
}

#[test]
fn a_torque_rate_kink_does_not_lock_the_telescope_out() {
    let t = trial_63(&[]);
    let total = t["sensing_per_axis_arcsec"].as_f64().unwrap() * 2f64.sqrt();
    assert!((total - 1e-4 * 1.3f64.powi(31)).abs() < 1e-9, "level {total}″");
    let m = &t["metrics"];
    // At most 1 % of the 600 measured samples.
    assert!(m["telescope_rejected"].as_u64().unwrap() <= 6, "{m}");
    let rms = m["rms_los_arcsec"].as_f64().unwrap();
    assert!(rms < total, "RMS pointing {rms}″ at total sensing {total}″: {m}");
    // The same trial without the drift test: the lock-out comes back.
    let off = trial_63(&["estimator.drift_window=0"]);
    let rms_off = off["metrics"]["rms_los_arcsec"].as_f64().unwrap();
    assert!(rms_off > total, "without the drift test: {rms_off}″");
}
