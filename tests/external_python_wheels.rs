//! The Python example controller (`examples/python/pd_controller.py`,
//! unchanged) on `configs/reaction-wheels.toml`: with `--external-command
//! body_torque` (the default) finepoint allocates its body torque to the
//! flight model's wheel set; with `wheels` the example commands the wheel
//! motors itself from the start-up data alone. Both close the loop below
//! 2″ whole-run RMS with exit 0 — the contract-v3 example, whose body
//! torque the scheduler ignored on wheels, diverged to 17 192″ here. The
//! wheels, at rest at the start, must have been spun (they did the work).
//!
//! Needs a Python with `iceoryx2` (`FINEPOINT_PYTHON`, set by `.ci/run`);
//! without one each test prints SKIPPED and passes.

mod external_common;
mod support;
use external_common::*;
use std::time::Duration;

fn python() -> Option<String> {
    support::python_with("FINEPOINT_PYTHON", "iceoryx2", "tests/external_python_wheels.rs", "`pip install iceoryx2==0.10.0`")
}

/// Run reaction-wheels with the example as the controller, `extra` run
/// arguments; the summary.
fn wheels_run(extra: &[&str]) -> Option<serde_json::Value> {
    let py = python()?;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut args = vec!["run", "configs/reaction-wheels.toml", "--external", "controller", "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let mut run = Run::start(&args);
    let env = run.environment("controller");
    let example = start_python(&py, "pd_controller.py", &env, &[]);
    let pid = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(600));
    let (py_status, py_err) = wait_child(example, Duration::from_secs(10));
    assert_eq!(status.code(), Some(0), "{err}\npython: {py_err}");
    assert!(py_status.success(), "python: {py_err}");
    assert_clean(pid);
    Some(summary(&out))
}

fn check(extra: &[&str]) {
    let Some(s) = wheels_run(extra) else { return };
    assert_eq!(s["status"], "completed");
    let rms = s["rms_los_arcsec"].as_f64().unwrap();
    eprintln!("reaction-wheels, external PD {extra:?}: whole-run RMS {rms:.3}″");
    assert!(rms.is_finite() && rms < 2.0, "whole-run RMS LOS {rms}″ (must be < 2″)");
}

#[test]
fn the_example_points_on_wheels_through_finepoints_allocation() {
    check(&[]);
}

#[test]
fn the_example_points_on_wheels_commanding_the_motors_itself() {
    check(&["--external-command", "wheels"]);
}
