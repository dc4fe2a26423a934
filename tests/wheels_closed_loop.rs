//! Reaction wheels in the closed loop (issue 10): `configs/reaction-wheels.toml`
//! — a 4-wheel RW400-class pyramid at ±1000 rpm with friction, a 16-bit
//! torque command, torque noise, static and dynamic imbalance, and
//! magnetorquers — points at sub-arcsecond; an instantaneously sampled gyro
//! would alias the imbalance jitter; and over two orbits the desaturation
//! law keeps the wheel momentum far below half its limit while the whole-run
//! pointing stays below 1″ (the desaturation check; ≈ 14 s per
//! two-orbit run here, so it runs in CI).
//!
//! Measured (300 s, settled after 60 s): 0.61″; with the Command reporting
//! the law's torque instead of what the rounded wheel commands give, 1.0006″
//! (the first test's bound is 0.8″); with the instantaneous gyro 7.8″. The
//! pyramid's friction at ±1000 rpm along the null vector cancels on the
//! body, so friction compensation shows only off the bias (the orthogonal
//! set: 1262″ without it). Two orbits: whole-run 0.74″ (settled 0.55″),
//! net momentum ≤ 2.6e-4 N·m·s (0.5 % of one wheel's 0.05), no zero
//! crossing.

use std::path::Path;
use std::process::Command;

fn run(out: &Path, sets: &[&str]) -> serde_json::Value {
    let mut args = vec!["run", "configs/reaction-wheels.toml", "--transport", "inproc", "--out", out.to_str().unwrap()];
    for s in sets {
        args.extend(["--set", s]);
    }
    let o = Command::new(env!("CARGO_BIN_EXE_finepoint")).args(&args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap()
}

/// Largest and last net wheel momentum |Σ J_w Ω_j a_j| in trajectory.csv, N·m·s.
fn net_momentum(out: &Path) -> (f64, f64) {
    let mut r = csv::Reader::from_path(out.join("trajectory.csv")).unwrap();
    let head = r.headers().unwrap().clone();
    let col = |n: &str| head.iter().position(|h| h == n).unwrap_or_else(|| panic!("no column {n}"));
    let c = [col("wheel_momentum_x_nms"), col("wheel_momentum_y_nms"), col("wheel_momentum_z_nms")];
    let (mut max, mut last) = (0.0f64, 0.0);
    for rec in r.records() {
        let rec = rec.unwrap();
        let h = c.iter().map(|i| rec[*i].parse::<f64>().unwrap().powi(2)).sum::<f64>().sqrt();
        (max, last) = (max.max(h), h);
    }
    (max, last)
}

fn settled(s: &serde_json::Value) -> f64 {
    s["rms_los_settled_arcsec"].as_f64().unwrap()
}

#[test]
fn the_wheel_loop_points_at_sub_arcsecond_with_every_imperfection_on() {
    let dir = tempfile::tempdir().unwrap();
    let s = run(&dir.path().join("rw"), &["clock.duration_s=300.0"]);
    assert!(settled(&s) < 0.8, "settled RMS {}″: {s}", settled(&s));
    let w = &s["wheels"];
    assert_eq!(w["zero_crossings"], 0, "{w}");
    assert_eq!(w["saturated_ticks"], 0, "{w}");
}

#[test]
fn an_instantaneous_gyro_sample_aliases_the_imbalance_jitter() {
    let dir = tempfile::tempdir().unwrap();
    let integrating = run(&dir.path().join("int"), &["clock.duration_s=300.0"]);
    let sampled = run(&dir.path().join("inst"), &["clock.duration_s=300.0", "gyro.integrating=false"]);
    let (a, b) = (settled(&integrating), settled(&sampled));
    assert!(b > 3.0 * a, "instantaneous {b}″ vs integrating {a}″");
    // Without imbalance the gyro kind hardly matters: the jitter is the cause.
    let quiet =
        ["clock.duration_s=300.0", "actuator.wheels.static_imbalance_kg_m=0", "actuator.wheels.dynamic_imbalance_kg_m2=0"];
    let q_int = settled(&run(&dir.path().join("qint"), &quiet));
    let q_inst = settled(&run(&dir.path().join("qinst"), &[&quiet[..], &["gyro.integrating=false"]].concat()));
    assert!(q_inst < 1.5 * q_int, "without imbalance: instantaneous {q_inst}″ vs integrating {q_int}″");
}

#[test]
fn two_orbits_keep_the_wheel_momentum_low_and_the_pointing_below_1_arcsec() {
    // ISS-like orbit, a = 6795 km: T = 2π √(a³/μ) = 5574 s; two orbits.
    let two_orbits = 2.0 * std::f64::consts::TAU * (6.795e6f64.powi(3) / 3.986004415e14).sqrt();
    let duration = format!("clock.duration_s={}", two_orbits.round());
    let dir = tempfile::tempdir().unwrap();
    let (dumped, free) = (dir.path().join("dumped"), dir.path().join("free"));
    let s = run(&dumped, &[&duration]);
    assert!(s["rms_los_arcsec"].as_f64().unwrap() < 1.0, "whole-run RMS: {s}");
    let w = &s["wheels"];
    assert!(w["max_momentum_fraction"].as_f64().unwrap() < 0.5, "{w}");
    assert_eq!(w["zero_crossings"], 0, "{w}");
    // The same two orbits without dumping (the desaturation gain at 0):
    // the momentum the disturbances build up is what the dumping removed.
    run(&free, &[&duration, "controller.desaturation_gain_per_s=0"]);
    let ((max_d, last_d), (_, last_f)) = (net_momentum(&dumped), net_momentum(&free));
    assert!(max_d < 0.5 * 0.05, "net momentum {max_d} N·m·s");
    assert!(last_d < 0.5 * last_f, "after two orbits: dumped {last_d} vs undumped {last_f} N·m·s");
}
