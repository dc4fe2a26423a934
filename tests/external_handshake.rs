//! The handshake of contract v4, with the Python example as the external
//! node: a refused mirror *receives* the refusal (it prints the
//! scheduler's reason and exits without opening a data port); a node
//! killed after its accepted Hello ends the run at once (exit 1, naming
//! it) instead of after `--external-timeout-s`; a run that fails at
//! start-up writes summary.json; `--external-env FILE` writes the
//! environment as JSON and as a shell file the node can be started from.
//!
//! Needs a Python with `iceoryx2` (`FINEPOINT_PYTHON`, set by `.ci/run`);
//! without one each test prints SKIPPED and passes.

mod external_common;
mod support;
use external_common::*;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn python() -> Option<String> {
    support::python_with("FINEPOINT_PYTHON", "iceoryx2", "tests/external_handshake.rs", "`pip install iceoryx2==0.10.0`")
}

/// The example controller with the printed environment plus `extra`.
fn start_example(py: &str, env: &[(String, String)], extra: &[(&str, &str)]) -> Child {
    start_python(py, "pd_controller.py", env, extra)
}

#[test]
fn a_refused_mirror_receives_the_reason() {
    let Some(py) = python() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path(), 10.0);
    let out = dir.path().join("out");
    let mut run = Run::start(&["run", scn.to_str().unwrap(), "--external", "controller", "--out", out.to_str().unwrap()]);
    let env = run.environment("controller");
    let example = start_example(&py, &env, &[("FINEPOINT_EXAMPLE_BREAK", "extra-field")]);
    let pid = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(60));
    let (py_status, py_err) = wait_child(example, Duration::from_secs(10));
    assert_eq!(status.code(), Some(1), "{err}");
    assert!(err.contains("it was sent the reason"), "{err}");
    assert_eq!(py_status.code(), Some(1), "the refused example exits 1: {py_err}");
    assert!(py_err.contains("refused by the scheduler"), "the node heard the refusal: {py_err}");
    assert!(py_err.contains("size 152 bytes (expected 144)"), "with the scheduler's reason: {py_err}");
    assert!(!py_err.contains("corrupted"), "no iceoryx2 complaint about removed files: {py_err}");
    // The run failed at start-up and says so in its summary.
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    assert_eq!(s["tick_reached"].as_u64(), Some(0));
    assert!(s["reason"].as_str().unwrap().contains("refused"), "{}", s["reason"]);
    assert_clean(pid);
}

#[test]
fn a_node_killed_after_its_hello_ends_the_run_at_once() {
    let Some(py) = python() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path(), 10.0);
    let out = dir.path().join("out");
    let mut run = Run::start(&["run", scn.to_str().unwrap(), "--external", "controller", "--out", out.to_str().unwrap()]);
    let env = run.environment("controller");
    let mut example = start_example(&py, &env, &[("FINEPOINT_EXAMPLE_BREAK", "stall-after-hello")]);
    // Wait until the example says it was accepted (its Hello answered).
    let stderr = example.stderr.take().unwrap();
    let mut lines = std::io::BufRead::lines(std::io::BufReader::new(stderr));
    let accepted = lines.by_ref().map_while(Result::ok).find(|l| l.contains("pd_controller: accepted"));
    assert!(accepted.is_some(), "the example was accepted");
    example.kill().unwrap();
    let killed = Instant::now();
    example.wait().unwrap();
    let pid = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(30));
    let took = killed.elapsed();
    eprintln!("run ended {:.0} ms after the node was killed", took.as_secs_f64() * 1e3);
    assert_eq!(status.code(), Some(1), "{err}");
    assert!(err.contains("the controller process died"), "{err}");
    assert!(err.contains("gone after its hello"), "{err}");
    // Not the 30 s of `--external-timeout-s`: the death is seen within a slice.
    assert!(took < Duration::from_secs(2), "the run ended {took:?} after the kill");
    assert_eq!(summary(&out)["status"], "failed");
    assert_clean(pid);
}

#[test]
fn external_env_writes_json_and_a_shell_file_to_start_the_node_from() {
    let Some(py) = python() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path(), 20.0);
    let out = dir.path().join("out");
    let json = dir.path().join("fp.json");
    std::fs::write(&json, "stale").unwrap();
    let mut run = Run::start(&[
        "run",
        scn.to_str().unwrap(),
        "--external",
        "controller",
        "--external-env",
        json.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let printed = run.environment("controller");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    for (k, val) in &printed {
        assert_eq!(v["controller"][k].as_str(), Some(val.as_str()), "{k} in the JSON file is what was printed");
    }
    // Started from the shell file alone, as a script would.
    let sh = dir.path().join("fp.sh");
    let script = format!(". '{}' && exec '{py}' '{}'", sh.display(), root().join("examples/python/pd_controller.py").display());
    let node = Command::new("sh").args(["-c", &script]).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
    let pid = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(120));
    let (node_status, node_err) = wait_child(node, Duration::from_secs(10));
    assert_eq!(status.code(), Some(0), "{err}\nnode: {node_err}");
    assert!(node_status.success(), "{node_err}");
    assert_eq!(summary(&out)["status"], "completed");
    assert_clean(pid);
}
