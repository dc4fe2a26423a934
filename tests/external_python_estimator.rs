//! An estimator in Python (`examples/python/gyro_estimator.py`: a
//! gyro-propagated complementary filter of a few dozen lines, telescope and
//! star tracker corrections, no disturbance estimate) as the external
//! estimator of paper-demo, with finepoint's own MPC: exit 0, the Python
//! pid in the summary, its hop and compute histograms filled on every tick,
//! and the knowledge error near the gyro-only prediction limit of a 1 Hz
//! loop with 0.5″ telescope noise (≈ 0.41″, docs/flight-software.md) —
//! bounded here at 1″, where a filter with a sign error in its telescope
//! correction or its quaternion convention does not converge at all.
//!
//! Needs a Python with `iceoryx2` (`FINEPOINT_PYTHON`, set by `.ci/run`);
//! without one the test prints SKIPPED and passes.

mod external_common;
mod support;
use external_common::*;
use std::time::Duration;

#[test]
fn the_python_estimator_closes_the_paper_demo_loop() {
    let install = "`pip install iceoryx2==0.10.0`";
    let Some(py) = support::python_with("FINEPOINT_PYTHON", "iceoryx2", "tests/external_python_estimator.rs", install) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut run = Run::start(&["run", "configs/paper-demo.toml", "--external", "estimator", "--out", out.to_str().unwrap()]);
    let env = run.environment("estimator");
    let node = start_python(&py, "gyro_estimator.py", &env, &[]);
    let py_pid = node.id();
    let pid = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(300));
    let (py_status, py_err) = wait_child(node, Duration::from_secs(10));
    assert_eq!(status.code(), Some(0), "{err}\npython: {py_err}");
    assert!(py_status.success(), "python: {py_err}");
    let s = summary(&out);
    assert_eq!(s["status"], "completed");
    assert_eq!(s["processes"]["estimator"].as_u64(), Some(py_pid as u64));
    for h in ["estimator_compute", "sensors_to_estimator", "estimator_to_controller"] {
        assert_eq!(s["latency"][h]["count"].as_u64(), Some(600), "latency histogram {h}: {}", s["latency"]);
    }
    let knowledge = s["estimator"]["rms_los_knowledge_settled_arcsec"].as_f64().unwrap();
    let settled = s["rms_los_settled_arcsec"].as_f64().unwrap();
    eprintln!("python estimator: knowledge {knowledge:.3}″, settled pointing {settled:.3}″, whole run {}″", s["rms_los_arcsec"]);
    assert!(knowledge.is_finite() && knowledge < 1.0, "knowledge error {knowledge}″ (< 1″)");
    assert!(settled.is_finite() && settled < 2.0, "settled pointing {settled}″ (< 2″)");
    assert_clean(pid);
}
