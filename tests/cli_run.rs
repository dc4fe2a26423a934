//! `finepoint run` end to end: the files it writes, the summary keys the
//! closed-loop issue names, and clear errors (file and key) for bad scenarios.

use std::process::Command;

fn finepoint(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

#[test]
fn run_writes_trajectory_plot_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out =
        finepoint(&["run", "configs/paper-demo.toml", "--transport", "inproc", "--out", dir.path().to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "scenario",
        "ticks",
        "controller",
        "rms_los_arcsec",
        "rms_los_settled_arcsec",
        "rms_attitude_3axis_arcsec",
        "max_abs_torque_nm",
        "digest",
    ] {
        assert!(!s[k].is_null(), "summary lacks {k}");
    }
    for k in ["solved", "almost_solved", "fallbacks"] {
        assert!(s["mpc"][k].is_u64(), "mpc.{k}");
    }
    for k in ["p50", "p99", "max"] {
        assert!(s["mpc"]["solve_us"][k].as_f64().unwrap() > 0.0, "mpc.solve_us.{k}");
    }
    assert!(s["estimator"]["nees_mean"].is_number());
    assert_eq!(s["digest"].as_str().unwrap().len(), 64);
    let on_disk: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(on_disk, s);
    let csv = std::fs::read_to_string(dir.path().join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 601);
    assert!(csv.lines().next().unwrap().contains("los_err_arcsec"));
    let svg = std::fs::read_to_string(dir.path().join("pointing.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("1″"));
    let text = finepoint(&["run", "configs/lqr-baseline.toml", "--out", dir.path().join("lqr").to_str().unwrap()]);
    assert!(text.status.success());
    assert!(String::from_utf8_lossy(&text.stdout).contains("RMS LOS error"));
}

#[test]
fn bad_scenarios_name_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/paper-demo.toml")).unwrap();
    for (edit, expect) in [
        (base.replace("horizon = 20", "horizon = 5"), "controller.horizon"),
        (base.replace("period_s = 1.0", "period_s = -1.0"), "clock.period_s"),
        (base.replace("[clock]", "[clock]\nbogus_key = 3"), "bogus_key"),
        (base.replace("epoch = \"2020-05-01T01:00:00Z\"", "epoch = \"2020-13-01T01:00:00Z\""), "epoch"),
        (base.replace("sigma_arcsec = 0.5", "sigma_arcsec = nan"), "sigma_arcsec"),
        (base.replace("semi_major_axis_km = 6795.0", "semi_major_axis_km = 6000.0"), "orbit.semi_major_axis_m"),
    ] {
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, &edit).unwrap();
        let out = finepoint(&["run", path.to_str().unwrap(), "--out", dir.path().join("o").to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{expect}: {err}");
        assert!(err.contains(expect) && err.contains("bad.toml"), "{expect}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let missing = finepoint(&["run", "configs/does-not-exist.toml"]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("does-not-exist.toml"));
}
