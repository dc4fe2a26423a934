//! A recorded reaction-wheel run replays bit for bit (`replay --full`
//! re-runs the wheels, magnetorquers and their sensors from the recorded
//! commands and seeds, then the nodes), across transports; and the inproc
//! and ipc transports give the same digest for a wheel run.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn finepoint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// Record configs/reaction-wheels.toml for `seconds` over `transport`; the log and the digest.
fn record(dir: &Path, seconds: f64, transport: &str) -> (PathBuf, String) {
    let log = dir.join(format!("rw-{transport}.fplog"));
    let o = finepoint(&[
        "run",
        "configs/reaction-wheels.toml",
        "--set",
        &format!("clock.duration_s={seconds:.1}"),
        "--transport",
        transport,
        "--record",
        log.to_str().unwrap(),
        "--out",
        dir.join(format!("out-{transport}")).to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(s["wheels"].is_object(), "a wheel run");
    (log, s["digest"].as_str().unwrap().to_string())
}

#[test]
fn a_recorded_wheel_run_replays_bit_for_bit_on_both_transports() {
    let dir = tempfile::tempdir().unwrap();
    let (log, _) = record(dir.path(), 30.0, "inproc");
    for rep in ["inproc", "ipc"] {
        let o = finepoint(&["replay", log.to_str().unwrap(), "--transport", rep, "--full"]);
        assert!(o.status.success(), "replay over {rep}: {}", text(&o));
        assert!(text(&o).contains("identical: 30 ticks, 90 records"), "{}", text(&o));
    }
}

#[test]
fn inproc_and_ipc_give_the_same_digest_for_a_wheel_run() {
    let dir = tempfile::tempdir().unwrap();
    let (_, inproc) = record(dir.path(), 20.0, "inproc");
    let (_, ipc) = record(dir.path(), 20.0, "ipc");
    assert_eq!(inproc, ipc);
}
