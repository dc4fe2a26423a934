//! One exit code per class of outcome, as CI reads them: 0 success, 1 a run
//! that failed, 2 a usage or configuration error (bad option, scenario or
//! file; clap's code for a bad option), never a panic. Signals (130/143) are
//! in tests/signals.rs, dead and hung peers in tests/dead_peers.rs, a replay
//! that differs (1) and damaged logs (2) in tests/record_replay.rs.

mod support;
use std::path::Path;
use support::*;

fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let o = finepoint().args(args).output().unwrap();
    let (out, err) = (String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned());
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    (o.status.code(), out, err)
}

#[test]
fn configuration_errors_exit_2_naming_what_to_change() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let write = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let demo = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml")).unwrap();
    let malformed = write("malformed.toml", "name = \"x\"\n[clock\n");
    let range = write("range.toml", &demo.replace("period_s = 1.0", "period_s = -1.0"));
    let huge =
        write("huge.toml", &demo.replace("duration_s = 600.0", "duration_s = 1e7").replace("period_s = 1.0", "period_s = 1e-3"));
    let timeout = write("timeout.toml", &(demo.clone() + "\n[timing]\npeer_timeout_s = 0.0\n"));
    let arrival = write("arrival.toml", &(demo.clone() + "\n[timing]\napply_command = \"at_arrival\"\n"));
    let foreign = write("foreign.fplog", "this is not a log");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["run", "no/such/scenario.toml"], "no/such/scenario.toml"),
        (vec!["run", &malformed], "line 2"),
        (vec!["run", &range], "clock.period_s"),
        (vec!["run", &huge, "--transport", "inproc"], "at most 100000000 ticks"),
        (vec!["run", &timeout], "timing.peer_timeout_s"),
        (vec!["run", &arrival, "--transport", "inproc"], "--mode paced"),
        (vec!["replay", &foreign], "not a finepoint log"),
        (vec!["log", "no/such.fplog"], "no/such.fplog"),
        (vec!["run", "configs/paper-demo.toml", "--mode", "paced", "--speedup", "1e10"], "--speedup"),
        (vec!["run", "configs/paper-demo.toml", "--mode", "nonsense"], "--mode"),
    ];
    for (args, key) in cases {
        let (code, _, err) = run(&args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(key), "{args:?} does not name {key}: {err}");
        // The OS error of a missing file is printed once, not twice.
        assert!(err.matches("No such file").count() <= 1, "{err}");
    }
}

#[test]
fn success_is_0_and_a_numeric_fault_is_a_failed_run_1() {
    let dir = tempfile::tempdir().unwrap();
    let ok = scenario(dir.path(), 20.0, "");
    let (code, _, err) =
        run(&["run", ok.to_str().unwrap(), "--transport", "inproc", "--out", dir.path().join("a").to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");

    // The controller's command of tick 7 carries a NaN (the [timing] knob): over
    // both transports the scheduler refuses it at the boundary, naming tick,
    // channel and field, and the files hold the 7 ticks before.
    for transport in ["inproc", "ipc"] {
        let sub = dir.path().join(transport);
        std::fs::create_dir_all(&sub).unwrap();
        let nan = scenario(&sub, 20.0, "\n[timing]\ncontroller_nan_at_tick = 7\n");
        let out = sub.join("out");
        let child = spawn(&["run", nan.to_str().unwrap(), "--transport", transport, "--out", out.to_str().unwrap()]);
        let pid = child.id();
        let (status, _, _, err) = wait_exit(child, std::time::Duration::from_secs(60));
        assert_eq!(status.code(), Some(1), "{transport}: {err}");
        assert!(err.contains("tick 7") && err.contains("`command`") && err.contains("torque_b_nm[0]"), "{transport}: {err}");
        let s = summary(&out);
        assert_eq!(s["status"], "failed");
        assert_eq!(s["ticks"], 7);
        assert_no_shm(pid);
        assert!(children_of(pid).is_empty());
    }
}
