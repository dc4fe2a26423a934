//! Issue 25, item 9: logs crafted with intact checksums are refused when
//! read, with exit 2 and a message naming what is wrong — an all-zero
//! sensor record (its message says tick 0 inside tick 3's frame; a replay
//! used to wait 2 s for an estimator that answered another tick), a header
//! whose transport or mode no run writes, and a header seed that is not
//! the recorded scenario's.

mod log_bytes;
use finepoint_runtime::record::Channel;
use log_bytes::{command_payload_offset, refresh_crc, rewrite_header};
use std::process::Command;

fn finepoint(args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
    (o.status.code(), format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)))
}

#[test]
fn crafted_logs_are_refused_naming_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/paper-demo-60.fplog")).unwrap();
    // Tick 3's sensor payload: two records (17 bytes of frame each) before its command's.
    let (sensors, estimate) = (Channel::Sensors.payload_len(), Channel::Estimate.payload_len());
    let sensors_at = command_payload_offset(&good, 3) - 17 - estimate - 17 - sensors;
    let mut zero = good.clone();
    zero[sensors_at..sensors_at + sensors].fill(0);
    refresh_crc(&mut zero, sensors_at);
    let bogus_transport = rewrite_header(&good, |h| h["transport"] = "bogus".into());
    let bogus_mode = rewrite_header(&good, |h| h["mode"] = "bogus".into());
    let other_seed = rewrite_header(&good, |h| h["seed"] = 2.into());
    let cases = [
        ("zero", zero, "the sensors message says tick 0, framed as tick 3"),
        ("transport", bogus_transport, "transport \"bogus\""),
        ("mode", bogus_mode, "mode \"bogus\""),
        ("seed", other_seed, "seed 2 is not the recorded scenario's seed 1"),
    ];
    for (name, bytes, needle) in cases {
        let p = dir.path().join(format!("{name}.fplog"));
        std::fs::write(&p, bytes).unwrap();
        for args in [&["log", p.to_str().unwrap()][..], &["replay", p.to_str().unwrap(), "--transport", "inproc"]] {
            let (code, t) = finepoint(args);
            assert_eq!(code, Some(2), "{name} {args:?}: {t}");
            assert!(t.contains(needle), "{name} {args:?}: expected {needle:?} in {t}");
        }
    }
}
