//! `finepoint run --external`: a node the scheduler does not start. Here
//! the external node is finepoint's own `node` subcommand, started by the
//! test itself (its parent is the test, not the scheduler) with the prefix
//! the scheduler printed. The independent reference: an external node runs
//! the same code over the same wire as a spawned one, and lockstep is
//! deterministic, so the closed loop must be bit-identical (same digest) to
//! an ordinary run of the scenario.

mod external_common;
use external_common::*;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// Start `finepoint node <role> --external --prefix P < scenario`, as a
/// user would by hand.
fn start_node(role: &str, prefix: &str, scenario: &std::path::Path) -> Child {
    Command::new(FINEPOINT)
        .args(["node", role, "--external", "--prefix", prefix])
        .stdin(std::fs::File::open(scenario).unwrap())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn parent_of(pid: u32) -> u32 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
    stat.rsplit_once(')').unwrap().1.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// Run `scn` with `roles` external, each served by a `finepoint node`
/// started here; the summary and the external pids.
fn external_run(scn: &std::path::Path, out: &std::path::Path, roles: &[&str]) -> (serde_json::Value, Vec<u32>) {
    let ext = roles.join(",");
    let mut run = Run::start(&["run", scn.to_str().unwrap(), "--external", &ext, "--out", out.to_str().unwrap()]);
    let mut nodes = vec![];
    for role in roles {
        let env = run.environment(role);
        let node = start_node(role, env_value(&env, "FINEPOINT_PREFIX"), scn);
        assert_eq!(parent_of(node.id()), std::process::id(), "the external node is the test's child, not the scheduler's");
        nodes.push(node);
    }
    let pids: Vec<u32> = nodes.iter().map(|n| n.id()).collect();
    let scheduler = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(120));
    assert_eq!(status.code(), Some(0), "{err}");
    for n in nodes {
        let (s, e) = wait_child(n, Duration::from_secs(10));
        assert!(s.success(), "external node: {s}: {e}");
    }
    assert_clean(scheduler);
    (summary(out), pids)
}

/// The digest of `scn` run with the scheduler's own node processes (outputs in `dir`/own).
fn own_digest(scn: &std::path::Path, dir: &std::path::Path) -> serde_json::Value {
    let out = dir.join("own");
    let o = Command::new(FINEPOINT).args(["run", scn.to_str().unwrap(), "--out", out.to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    summary(&out)["digest"].clone()
}

/// A long run (10⁵ ticks) in `dir` whose controller is a `finepoint node`
/// started here, once the scheduler says it connected: the run, the node,
/// the output directory.
fn connected_external_controller(dir: &std::path::Path) -> (Run, Child, std::path::PathBuf) {
    let scn = scenario(dir, 100_000.0);
    let out = dir.join("out");
    let mut run = Run::start(&["run", scn.to_str().unwrap(), "--external", "controller", "--out", out.to_str().unwrap()]);
    let env = run.environment("controller");
    let node = start_node("controller", env_value(&env, "FINEPOINT_PREFIX"), &scn);
    run.wait_line(|l| l.starts_with("external controller: connected"));
    (run, node, out)
}

#[test]
fn an_external_controller_closes_the_same_loop_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path(), 40.0);
    let (ext, pids) = external_run(&scn, &dir.path().join("ext"), &["controller"]);
    assert_eq!(ext["status"], "completed");
    assert_eq!(ext["processes"]["controller"].as_u64(), Some(pids[0] as u64));
    assert_eq!(ext["external"], serde_json::json!(["controller"]), "summary.json names the external node");
    for h in ["controller_compute", "controller_solve", "estimator_to_controller", "controller_to_scheduler"] {
        assert_eq!(ext["latency"][h]["count"].as_u64(), Some(40), "latency histogram {h}: {}", ext["latency"]);
    }
    // The same scenario with the scheduler's own children.
    assert_eq!(ext["digest"], own_digest(&scn, dir.path()), "an external controller must change nothing but the process");
}

#[test]
fn external_estimator_and_controller_together() {
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path(), 20.0);
    let (ext, pids) = external_run(&scn, &dir.path().join("ext"), &["estimator", "controller"]);
    assert_eq!(ext["processes"]["estimator"].as_u64(), Some(pids[0] as u64));
    assert_eq!(ext["processes"]["controller"].as_u64(), Some(pids[1] as u64));
    assert_eq!(ext["external"], serde_json::json!(["estimator", "controller"]));
    assert_eq!(ext["latency"]["estimator_compute"]["count"].as_u64(), Some(20));
    assert_eq!(ext["digest"], own_digest(&scn, dir.path()));
}

#[test]
fn no_external_node_fails_after_the_timeout_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path(), 10.0);
    let out = dir.path().join("out");
    let run = Run::start(
        &["run", scn.to_str().unwrap(), "--external", "controller", "--external-timeout-s", "0.5", "--out"]
            .into_iter()
            .chain([out.to_str().unwrap()])
            .collect::<Vec<_>>(),
    );
    let pid = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(30));
    assert_eq!(status.code(), Some(1), "{err}");
    assert!(err.contains("the external controller said no hello within 0.5 s"), "{err}");
    assert!(err.contains("--external-timeout-s"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_clean(pid);
}

#[test]
fn a_killed_external_controller_fails_the_run_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let (run, mut node, out) = connected_external_controller(dir.path());
    std::thread::sleep(Duration::from_millis(500));
    node.kill().unwrap(); // SIGKILL: no goodbye
    node.wait().unwrap();
    let pid = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(30));
    assert_eq!(status.code(), Some(1), "{err}");
    assert!(err.contains(&format!("the controller process died (external pid {}", node.id())), "{err}");
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    assert!(s["reason"].as_str().unwrap().contains("controller"), "{s}");
    assert_clean(pid);
}

#[test]
fn a_stopped_external_controller_is_named_as_silent() {
    let dir = tempfile::tempdir().unwrap();
    let (run, mut node, _) = connected_external_controller(dir.path());
    std::thread::sleep(Duration::from_millis(300));
    // SAFETY: kill only sends a signal to the node we started.
    unsafe { libc::kill(node.id() as i32, libc::SIGSTOP) }; // alive, but says nothing
    let pid = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(30));
    node.kill().unwrap();
    node.wait().unwrap();
    assert_eq!(status.code(), Some(1), "{err}");
    assert!(err.contains("the controller sent nothing for 2 s"), "{err}");
    assert_clean(pid);
}

#[test]
fn a_hello_for_a_node_the_scheduler_runs_itself_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path(), 10.0);
    let out = dir.path().join("out");
    let mut run = Run::start(&["run", scn.to_str().unwrap(), "--external", "controller", "--out", out.to_str().unwrap()]);
    let env = run.environment("controller");
    let node = start_node("estimator", env_value(&env, "FINEPOINT_PREFIX"), &scn);
    let pid = run.pid();
    let (status, _, err) = run.finish(Duration::from_secs(30));
    assert_eq!(status.code(), Some(1), "{err}");
    assert!(err.contains("this run serves it itself"), "{err}");
    // The refused node gets the stop message (or sees the scheduler gone) and leaves.
    wait_child(node, Duration::from_secs(10));
    assert_clean(pid);
}

#[test]
fn sigint_while_waiting_for_the_external_node_exits_130() {
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path(), 10.0);
    let out = dir.path().join("out");
    let mut run = Run::start(&["run", scn.to_str().unwrap(), "--external", "controller", "--out", out.to_str().unwrap()]);
    run.environment("controller");
    let pid = run.pid();
    // SAFETY: kill only sends a signal to the run we started.
    assert_eq!(unsafe { libc::kill(pid as i32, libc::SIGINT) }, 0);
    let (status, _, err) = run.finish(Duration::from_secs(10));
    assert_eq!(status.code(), Some(130), "{err}");
    assert_clean(pid);
}

#[test]
fn external_needs_the_ipc_transport() {
    let o = Command::new(FINEPOINT)
        .current_dir(root())
        .args(["run", "configs/paper-demo.toml", "--transport", "inproc", "--external", "controller"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`--external` needs `--transport ipc`"));
    let o = Command::new(FINEPOINT)
        .current_dir(root())
        .args(["run", "configs/paper-demo.toml", "--external", "plant"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}
