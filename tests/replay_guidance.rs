//! After a replay that differs, the output says how many fields differ on
//! how many ticks, the largest absolute and relative differences over the
//! whole log (not only the first), and whether that looks like rounding or
//! a behaviour change. Expected numbers come from the bytes the test flips.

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

fn record(dir: &Path) -> PathBuf {
    let log = dir.join("run.fplog");
    let o = finepoint(&[
        "run",
        "configs/paper-demo.toml",
        "--set",
        "clock.duration_s=30",
        "--transport",
        "inproc",
        "--record",
        log.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    log
}

/// Flip the lowest mantissa bit of torque_b_nm[axis] of tick `k`; returns
/// the relative change it makes.
fn flip_torque(bytes: &mut [u8], k: usize, axis: usize) -> f64 {
    let p = command_payload_offset(bytes, k);
    let at = p + 16 + 8 * axis;
    let old = f64::from_le_bytes(bytes[at..at + 8].try_into().unwrap());
    bytes[at] ^= 0x01;
    let new = f64::from_le_bytes(bytes[at..at + 8].try_into().unwrap());
    refresh_crc(bytes, p);
    ((new - old) / old).abs()
}

fn replay(dir: &Path, name: &str, bytes: &[u8]) -> String {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    let o = finepoint(&["replay", p.to_str().unwrap(), "--transport", "inproc"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    text(&o)
}

/// The number after `label` on the line that has it.
fn number_after(t: &str, label: &str) -> f64 {
    let line = t.lines().find(|l| l.contains(label)).unwrap_or_else(|| panic!("no {label:?} in {t}"));
    let rest = &line[line.find(label).unwrap() + label.len()..];
    rest.trim_start().split(|c: char| c == ':' || c.is_whitespace()).next().unwrap().parse().unwrap()
}

#[test]
fn a_difference_is_counted_over_the_whole_log_and_classified() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read(record(dir.path())).unwrap();

    // Two one-ulp changes on ticks 5 and 17: rounding-sized, and the larger
    // relative one is the second (not the first difference).
    let mut rounding = good.clone();
    let r5 = flip_torque(&mut rounding, 5, 0);
    let r17 = flip_torque(&mut rounding, 17, 1);
    let t = replay(dir.path(), "rounding.fplog", &rounding);
    assert!(t.contains("differs at tick 5 on channel command: field torque_b_nm[0]"), "{t}");
    assert!(t.contains("2 field values differ (0 of them integers"), "{t}");
    assert!(t.contains("on 2 of 30 ticks"), "{t}");
    let (largest, at) = if r17 > r5 { (r17, "tick 17") } else { (r5, "tick 5") };
    let rel = number_after(&t, "largest relative difference");
    assert!((rel - largest).abs() <= 1e-3 * largest, "relative {rel} vs {largest}: {t}");
    assert!(t.lines().any(|l| l.contains("largest relative") && l.contains(at)), "{t}");
    assert!(t.contains("looks like rounding"), "{t}");
    assert!(t.contains("\"was\" = recorded in the log"), "{t}");

    // A status code that differs is a behaviour change, whatever the floats.
    let mut behaviour = rounding.clone();
    let p = command_payload_offset(&behaviour, 20);
    behaviour[p + 44] ^= 0x02;
    refresh_crc(&mut behaviour, p);
    let t = replay(dir.path(), "behaviour.fplog", &behaviour);
    assert!(t.contains("3 field values differ (1 of them integers"), "{t}");
    assert!(t.contains("on 3 of 30 ticks"), "{t}");
    assert!(t.contains("looks like a change of behaviour"), "{t}");
}
