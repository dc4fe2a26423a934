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
    assert_eq!(s["transport"], "inproc");
}

#[test]
fn default_run_is_ipc_and_reports_latency() {
    let dir = tempfile::tempdir().unwrap();
    let out = finepoint(&["run", "configs/lqr-baseline.toml", "--out", dir.path().to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    for want in ["RMS LOS error", "iceoryx2", "end_to_end", "p99.9", "deadline"] {
        assert!(text.contains(want), "{want} missing from:\n{text}");
    }
    let s: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["transport"], "ipc");
    let pids: Vec<u64> = ["scheduler", "estimator", "controller"].iter().map(|k| s["processes"][k].as_u64().unwrap()).collect();
    assert!(pids[0] != pids[1] && pids[1] != pids[2] && pids[0] != pids[2], "{pids:?}");
    for h in [
        "sensors_to_estimator",
        "estimator_to_controller",
        "controller_to_scheduler",
        "estimator_compute",
        "controller_compute",
        "end_to_end",
    ] {
        let p = &s["latency"][h];
        for k in ["count", "p50_ns", "p90_ns", "p99_ns", "p999_ns", "max_ns"] {
            assert!(p[k].is_u64(), "latency.{h}.{k}: {p}");
        }
        assert!(p["p50_ns"].as_u64() <= p["max_ns"].as_u64());
    }
    for k in ["budget_ns", "misses", "worst_overrun_ns"] {
        assert!(s["deadline"][k].is_u64());
    }
    assert!(s["placement"].as_str().unwrap().starts_with("unpinned"));
    let pinned = finepoint(&[
        "run",
        "configs/lqr-baseline.toml",
        "--pin",
        "0,0,0",
        "--out",
        dir.path().join("pinned").to_str().unwrap(),
        "--json",
    ]);
    assert!(pinned.status.success(), "{}", String::from_utf8_lossy(&pinned.stderr));
    let p: serde_json::Value = serde_json::from_slice(&pinned.stdout).unwrap();
    assert_eq!(p["placement"], "pinned: scheduler on CPU 0, estimator on CPU 0, controller on CPU 0");
    assert_eq!(p["digest"], s["digest"], "placement must not change behaviour");
    let hgrm = std::fs::read_to_string(dir.path().join("latency.hgrm")).unwrap();
    assert!(hgrm.lines().any(|l| l.starts_with("Tag=end_to_end,")), "{hgrm}");
    assert!(std::fs::read_to_string(dir.path().join("latency.svg")).unwrap().starts_with("<svg"));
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
        (base.replace("semi_major_axis_km = 6795.0", "semi_major_axis_km = 6000.0"), "orbit.semi_major_axis_km` = 6000"),
    ] {
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, &edit).unwrap();
        let out = finepoint(&["run", path.to_str().unwrap(), "--out", dir.path().join("o").to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "a configuration error exits 2: {expect}: {err}");
        assert!(err.contains(expect) && err.contains("bad.toml"), "{expect}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let missing = finepoint(&["run", "configs/does-not-exist.toml"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("does-not-exist.toml"));
}

#[test]
fn a_run_shorter_than_the_settled_window_says_so_instead_of_reporting_zero() {
    let dir = tempfile::tempdir().unwrap();
    let out = finepoint(&[
        "run",
        "configs/paper-demo.toml",
        "--transport",
        "inproc",
        "--set",
        "clock.duration_s=30",
        "--out",
        dir.path().to_str().unwrap(),
        "--json",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert_eq!(err.matches("report.settled_after_s").count(), 1, "one warning: {err}");
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(s["rms_los_settled_arcsec"].is_null(), "{}", s["rms_los_settled_arcsec"]);
    assert!(s["estimator"]["rms_los_knowledge_settled_arcsec"].is_null());
    assert_eq!(s["pointing"]["settled_ticks"], 0);
    assert!(s["pointing"]["max_los_whole_arcsec"].as_f64().unwrap() > 0.0);
}

#[test]
fn a_run_refused_before_its_first_tick_leaves_no_temporary_files() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("run.fplog");
    let out = finepoint(&[
        "run",
        "configs/paper-demo.toml",
        "--mode",
        "paced",
        "--speedup",
        "1e9",
        "--record",
        log.to_str().unwrap(),
        "--out",
        dir.path().join("out").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    let left: Vec<_> = walk(dir.path());
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// Every file under `dir`.
fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = vec![];
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}
