//! A wheel run's outputs: trajectory.csv has the wheel columns (each
//! documented in docs/csv-columns.md, in order, after the ideal run's), the run
//! writes wheels.svg, summary.json has the `wheels` object — and an ideal
//! run has none of them. The counters count what happened: a scripted
//! command that drives a wheel through zero at its torque limit, and back,
//! gives exactly two zero crossings and two saturated ticks.

mod columns;

use finepoint_msgs::{Command, Estimate};
use finepoint_plant::wheels::{WheelLayout, WheelSetConfig, RPM_TO_RAD_S};
use finepoint_runtime::plant_sim::{ActuatorCommand, PlantSim};
use finepoint_runtime::run_report::{Latency, RunStats, RunSummary};
use finepoint_runtime::scenario::load_scenario;
use finepoint_runtime::scheduler::{TickRecord, TickTiming};
use std::path::Path;
use std::process::{Command as Process, Output};

fn finepoint(args: &[&str]) -> Output {
    Process::new(env!("CARGO_BIN_EXE_finepoint")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

#[test]
fn a_wheel_run_writes_the_wheel_columns_plot_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rw");
    // The shipped scenario with three orthogonal wheels at 1000 / −1000 / 1500 rpm.
    let shipped = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/reaction-wheels.toml")).unwrap();
    let text = shipped
        .replace("layout = \"pyramid\"", "layout = \"orthogonal\"")
        .replace("initial_speed_rpm = [1000.0, -1000.0, 1000.0, -1000.0]", "initial_speed_rpm = [1000.0, -1000.0, 1500.0]");
    assert_ne!(text, shipped);
    let file = dir.path().join("orthogonal.toml");
    std::fs::write(&file, text).unwrap();
    let o = finepoint(&[
        "run",
        file.to_str().unwrap(),
        "--transport",
        "inproc",
        "--set",
        "clock.duration_s=20.0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut expected = columns::documented("trajectory.csv");
    expected.extend(columns::documented("trajectory.csv with wheels"));
    assert_eq!(columns::header(&text), expected);
    // The first row's speeds are the configured initial speeds; the 4th is empty.
    let mut rows = csv::Reader::from_reader(text.as_bytes());
    let head = rows.headers().unwrap().clone();
    let row = rows.records().next().unwrap().unwrap();
    let get = |name: &str| row.get(head.iter().position(|h| h == name).unwrap()).unwrap().to_string();
    assert_eq!(get("wheel_speed_0_rpm").parse::<f64>().unwrap(), 1000.0);
    assert_eq!(get("wheel_speed_3_rpm"), "");
    let hz: f64 = get("wheel_momentum_z_nms").parse().unwrap();
    assert!((hz - 1500.0 * RPM_TO_RAD_S * WheelSetConfig::default().inertia_kg_m2).abs() < 1e-12, "{hz}");
    assert_eq!(get("wheel_momentum_fraction").parse::<f64>().unwrap(), 0.3);
    let svg = std::fs::read_to_string(out.join("wheels.svg")).unwrap();
    assert!(svg.contains("wheel 2") && svg.contains("5000 rpm limit"), "wheels.svg lacks its curves or limits");
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let w = &s["wheels"];
    for k in ["max_speed_rpm", "zero_crossings", "saturated_ticks", "max_momentum_fraction"] {
        assert!(w[k].is_number(), "summary.json wheels.{k} missing: {w}");
    }
    assert!(w["max_speed_rpm"].as_f64().unwrap() >= 1500.0, "{w}");
    assert!(s["rms_los_substep_arcsec"].as_f64().unwrap() > 0.0);
}

#[test]
fn an_ideal_run_has_no_wheel_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ideal");
    let o = finepoint(&[
        "run",
        "tests/golden/paper-demo-60.toml",
        "--transport",
        "inproc",
        "--set",
        "clock.duration_s=5.0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert_eq!(columns::header(&text), columns::documented("trajectory.csv"));
    assert!(!out.join("wheels.svg").exists());
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(s.get("wheels").is_none(), "{}", s["wheels"]);
}

#[test]
fn a_scripted_zero_crossing_and_saturation_are_counted() {
    let mut scn = load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/reaction-wheels.toml")).unwrap();
    // No noise or friction: only the commands move the wheels.
    scn.actuator.wheels =
        WheelSetConfig { initial_speed_rpm: Some(vec![20.0, 1000.0, 1000.0]), ..WheelSetConfig::ideal(WheelLayout::Orthogonal) };
    let limit = scn.actuator.wheels.torque_limit_nm;
    let mut plant = PlantSim::new(&scn).unwrap();
    let mut stats = RunStats::new(&scn, 0.0, Latency::new(0, false));
    // Wheel 0: beyond its torque limit for 1 s (20 → ≈ −790 rpm), idle,
    // then back (≈ +20 rpm); the other wheels idle at 1000 rpm.
    let script = [-1.25 * limit, 0.0, 0.0, 0.0, 1.25 * limit, 0.0, 0.0];
    for (k, tau0) in script.iter().enumerate() {
        let (sample, truth) = plant.sample();
        let cmd = ActuatorCommand { wheel_torque_nm: [*tau0, 0.0, 0.0, 0.0], ..Default::default() };
        let (applied_b_nm, interval) = plant.advance(&cmd, 0);
        let mut command = Command { tick: k as u64, t_ns: sample.t_ns, ..Default::default() };
        cmd.fill(&mut command);
        let estimate = Estimate { tick: k as u64, t_ns: sample.t_ns, ..Default::default() };
        let r = TickRecord { truth, sample, estimate, command, applied_b_nm, interval, timing: TickTiming::default() };
        stats.push(&r);
    }
    let summary = RunSummary::new(&scn.name, scn.seed, "inproc", "mpc", &stats);
    let w = summary.wheels.expect("a wheel run has a wheels summary");
    assert_eq!(w.zero_crossings, 2, "{w:?}");
    assert_eq!(w.saturated_ticks, 2, "{w:?}");
    assert_eq!(summary.pointing.saturated_ticks, 2);
    // The fastest wheels are the idle ones at 1000 rpm (relative to a body
    // the script turns by ≈ 0.1 rad/s: within 2 rpm); wheel 0 reached only
    // 20 − τ_max (1/J_w + 1/J_xx) · 1 s ≈ −790 rpm.
    assert!((w.max_speed_rpm - 1000.0).abs() < 2.0, "{w:?}");
    assert!((w.max_momentum_fraction - w.max_speed_rpm / 5000.0).abs() < 1e-12, "{w:?}");
    let json = serde_json::to_value(&summary).unwrap();
    assert_eq!(json["wheels"]["zero_crossings"], 2);
}
