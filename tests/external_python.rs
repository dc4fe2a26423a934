//! The Python example (`examples/python/pd_controller.py`, only the
//! `iceoryx2` PyPI package 0.10.0 and ctypes) as the external controller of
//! paper-demo: the loop closes below 1″ RMS with the Python process's pid
//! and its latency histograms in the summary; and a mirror with one field
//! changed is refused by finepoint with a message naming what differs.
//!
//! Needs a Python with `iceoryx2` importable: `FINEPOINT_PYTHON` (set by
//! `.ci/run`, which installs it into a venv), else `python3` if it has the
//! package. Without one every test here prints SKIPPED and passes.

mod external_common;
mod support;
use external_common::*;
use std::process::Child;
use std::time::Duration;

/// A Python interpreter that can `import iceoryx2`, or None (SKIPPED).
fn python() -> Option<String> {
    support::python_with("FINEPOINT_PYTHON", "iceoryx2", "tests/external_python.rs", "`pip install iceoryx2==0.10.0`")
}

/// The example controller with the printed environment plus `extra`.
fn start_example(py: &str, env: &[(String, String)], extra: &[(&str, &str)]) -> Child {
    start_python(py, "pd_controller.py", env, extra)
}

#[test]
fn the_python_pd_controller_closes_the_paper_demo_loop() {
    let Some(py) = python() else { return };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut run = Run::start(&["run", "configs/paper-demo.toml", "--external", "controller", "--out", out.to_str().unwrap()]);
    let env = run.environment("controller");
    let example = start_example(&py, &env, &[]);
    let py_pid = example.id();
    let pid = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(300));
    let (py_status, py_err) = wait_child(example, Duration::from_secs(10));
    assert_eq!(status.code(), Some(0), "{err}\npython: {py_err}");
    assert!(py_status.success(), "python: {py_status}: {py_err}");
    let s = summary(&out);
    assert_eq!(s["status"], "completed");
    assert_eq!(s["processes"]["controller"].as_u64(), Some(py_pid as u64), "processes.controller is the Python pid");
    let rms = s["rms_los_arcsec"].as_f64().unwrap();
    assert!(rms.is_finite() && rms < 1.0, "RMS LOS {rms}″ (must be finite, < 1″)");
    for h in ["controller_compute", "controller_solve", "estimator_to_controller", "controller_to_scheduler"] {
        assert_eq!(s["latency"][h]["count"].as_u64(), Some(600), "latency histogram {h}: {}", s["latency"]);
    }
    assert_clean(pid);
}

/// Run with the example's mirror broken as `how`; the scheduler's stderr.
fn refused(how: &str) -> Option<String> {
    let py = python()?;
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path(), 10.0);
    let out = dir.path().join("out");
    let mut run = Run::start(&["run", scn.to_str().unwrap(), "--external", "controller", "--out", out.to_str().unwrap()]);
    let env = run.environment("controller");
    let example = start_example(&py, &env, &[("FINEPOINT_EXAMPLE_BREAK", how)]);
    let pid = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(60));
    let (py_status, py_err) = wait_child(example, Duration::from_secs(10));
    assert_eq!(status.code(), Some(1), "{err}");
    assert!(!py_status.success(), "the refused example must not succeed: {py_err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_clean(pid);
    Some(err)
}

#[test]
fn a_retyped_field_of_equal_size_is_refused_by_its_layout_hash() {
    // `iterations` as a 32-bit float: same size, same type name, so
    // iceoryx2 alone would accept it and misread every command.
    let Some(err) = refused("iterations-f32") else { return };
    assert!(err.contains("channel `command`"), "{err}");
    assert!(err.contains("layout hash"), "{err}");
    assert!(!err.contains("size 152"), "{err}");
}

#[test]
fn a_struct_of_another_size_is_refused_naming_both_sizes() {
    let Some(err) = refused("extra-field") else { return };
    assert!(err.contains("channel `command`"), "{err}");
    assert!(err.contains("size 152 bytes (expected 144)"), "{err}");
}
