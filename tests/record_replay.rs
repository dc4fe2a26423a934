//! Record and deterministic replay: a recorded run replays bit for bit on
//! both transports for every scenario; its digest is recomputable from the
//! log; a changed Command payload is reported at its tick and field (exit 1);
//! damaged logs (magic, version, corruption, truncation) give clear errors
//! naming the record and byte offset; the golden log in tests/golden replays.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
mod log_bytes;
use log_bytes::{command_payload_offset, refresh_crc};

fn finepoint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// Record `scenario` shortened to `seconds` over `transport`; returns the log path and the run's digest.
fn record(dir: &Path, scenario: &str, seconds: f64, transport: &str) -> (PathBuf, String) {
    let src =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs").join(format!("{scenario}.toml"))).unwrap();
    let scn = dir.join(format!("{scenario}.toml"));
    std::fs::write(&scn, src.replace("duration_s = 600.0", &format!("duration_s = {seconds:.1}"))).unwrap();
    let log = dir.join(format!("{scenario}-{transport}.fplog"));
    let o = finepoint(&[
        "run",
        scn.to_str().unwrap(),
        "--transport",
        transport,
        "--record",
        log.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    (log, s["digest"].as_str().unwrap().to_string())
}

fn log_digest(log: &Path) -> String {
    let o = finepoint(&["log", log.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let t = String::from_utf8_lossy(&o.stdout).into_owned();
    t.lines().find_map(|l| l.trim().strip_prefix("digest").map(|d| d.trim().to_string())).unwrap()
}

#[test]
fn record_then_replay_is_identical_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    for scenario in ["paper-demo", "fine-guidance-85mm", "slew", "lqr-baseline"] {
        for (rec, rep) in [("inproc", "ipc"), ("ipc", "inproc")] {
            let (log, digest) = record(dir.path(), scenario, 40.0, rec);
            assert_eq!(log_digest(&log), digest, "{scenario}: the log's digest is the run's");
            let o = finepoint(&["replay", log.to_str().unwrap(), "--transport", rep, "--full"]);
            assert!(o.status.success(), "{scenario} {rec}→{rep}: {}", text(&o));
            assert!(text(&o).contains("identical: 40 ticks, 120 records"), "{}", text(&o));
        }
    }
}

#[test]
fn a_changed_command_is_reported_at_its_tick() {
    let dir = tempfile::tempdir().unwrap();
    let (log, _) = record(dir.path(), "paper-demo", 30.0, "inproc");
    let mut bytes = std::fs::read(&log).unwrap();
    // Flip the lowest mantissa byte of torque_b_nm[1] of tick 17 (payload offset 16 + 8).
    let at = command_payload_offset(&bytes, 17) + 24;
    bytes[at] ^= 0x01;
    refresh_crc(&mut bytes, at - 24);
    let changed = dir.path().join("changed.fplog");
    std::fs::write(&changed, &bytes).unwrap();
    let o = finepoint(&["replay", changed.to_str().unwrap(), "--transport", "inproc"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("tick 17") && t.contains("command") && t.contains("torque_b_nm[1]"), "{t}");
    // Without refreshing the checksum the damage itself is reported.
    let mut raw = std::fs::read(&log).unwrap();
    raw[at] ^= 0x01;
    std::fs::write(&changed, &raw).unwrap();
    let o = finepoint(&["replay", changed.to_str().unwrap(), "--transport", "inproc"]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "a corrupted log is a bad input");
    assert!(t.contains("record 70") && t.contains("byte offset") && t.contains("checksum") && t.contains("tick 17"), "{t}");
}

#[test]
fn damaged_logs_are_rejected_clearly() {
    let dir = tempfile::tempdir().unwrap();
    let (log, _) = record(dir.path(), "paper-demo", 10.0, "inproc");
    let good = std::fs::read(&log).unwrap();
    let case = |name: &str, bytes: &[u8], expect: &[&str]| {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        for cmd in ["replay", "log"] {
            let o = finepoint(&[cmd, p.to_str().unwrap(), "--transport", "inproc"][..if cmd == "log" { 2 } else { 4 }]);
            let t = text(&o);
            // A damaged file is a bad input (2), not a failed run (1).
            assert_eq!(o.status.code(), Some(2), "{name} {cmd}: {t}");
            assert!(expect.iter().all(|e| t.contains(e)) && !t.contains("panicked"), "{name} {cmd}: {t}");
        }
    };
    let mut bad_magic = good.clone();
    bad_magic[0] = b'X';
    case("magic.fplog", &bad_magic, &["not a finepoint log"]);
    let mut bad_version = good.clone();
    bad_version[8] = 9;
    case("version.fplog", &bad_version, &["version 9", "not supported"]);
    // The last 173 bytes hold the trailer (73 bytes), tick 9's applied
    // record (49 bytes) and part of its command (record 38).
    case("truncated.fplog", &good[..good.len() - 173], &["record 38", "byte offset", "truncated"]);
    case("empty.fplog", &[], &["not a finepoint log"]);
    // A truncated log still shows its readable prefix.
    let p = dir.path().join("truncated.fplog");
    let o = finepoint(&["log", p.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("ticks              9"), "{}", text(&o));
}

#[test]
fn golden_log_replays_bit_for_bit() {
    // tests/golden/paper-demo-60.fplog was recorded from paper-demo-60.toml;
    // docs/record-replay.md explains how to re-record it when behaviour is meant to change.
    for transport in ["inproc", "ipc"] {
        let o = finepoint(&["replay", "tests/golden/paper-demo-60.fplog", "--full", "--transport", transport]);
        assert!(o.status.success(), "golden replay over {transport} differs:\n{}", text(&o));
        assert!(text(&o).contains("identical: 60 ticks, 180 records"), "{}", text(&o));
    }
}

#[test]
fn log_exports_every_channel_as_csv() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("csv");
    let o = finepoint(&["log", "tests/golden/paper-demo-60.fplog", "--csv", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    for (f, col) in [
        ("sensors.csv", "gyro_rad_s_0"),
        ("estimate.csv", "covariance_224"),
        ("command.csv", "torque_b_nm_2"),
        ("applied.csv", "command_missed"),
    ] {
        let t = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(t.lines().next().unwrap().contains(col), "{f}");
        assert_eq!(t.lines().count(), 61, "{f}");
    }
}
