//! Issue 25, item 5: a finished log ends with a trailer (tick count,
//! SHA-256 of the records, how the run ended). A log cut at a record
//! boundary — half of it, or just its trailer — is "truncated after tick
//! N": `log` exits 2 and `replay` exits 2 and never says "identical"; the
//! log of an interrupted run says so in its trailer.

mod support;
use finepoint_runtime::record::Channel;
use std::path::Path;
use std::time::Duration;
use support::*;

/// Header bytes and bytes per tick of the log `bytes` (format in
/// runtime/src/record/mod.rs: magic 8, version 4, length 4, JSON, CRC 4;
/// four records of 13 + payload + 4 bytes per tick).
fn layout(bytes: &[u8]) -> (usize, usize) {
    let json = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let chans = [Channel::Sensors, Channel::Estimate, Channel::Command, Channel::Applied];
    (16 + json + 4, chans.iter().map(|c| 17 + c.payload_len()).sum())
}

fn cmd<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> (Option<i32>, String) {
    let o = finepoint().args(args).output().unwrap();
    (o.status.code(), format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)))
}

/// `run` of paper-demo for `duration_s` in-process, recording `log`, outputs in `dir`/out.
fn recording_run(dir: &Path, duration_s: f64, log: &Path) -> Vec<String> {
    let scn = scenario(dir, duration_s, "");
    let out = dir.join("out");
    ["run", scn.to_str().unwrap(), "--transport", "inproc", "--record", log.to_str().unwrap(), "--out", out.to_str().unwrap()]
        .map(String::from)
        .to_vec()
}

#[test]
fn a_log_cut_at_a_record_boundary_is_truncated_for_log_and_replay() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("run.fplog");
    let (code, t) = cmd(&recording_run(dir.path(), 10.0, &log));
    assert_eq!(code, Some(0), "{t}");
    let (code, t) = cmd(&["log", log.to_str().unwrap()]);
    assert!(code == Some(0) && t.contains("run ended          completed"), "{t}");
    let good = std::fs::read(&log).unwrap();
    let (header, tick) = layout(&good);
    assert_eq!(good.len(), header + 10 * tick + 73, "10 ticks and a 73-byte trailer");
    for (name, len, last) in [("half", header + 5 * tick, 4), ("no-trailer", good.len() - 73, 9)] {
        let cut = dir.path().join(format!("{name}.fplog"));
        std::fs::write(&cut, &good[..len]).unwrap();
        let (code, t) = cmd(&["replay", cut.to_str().unwrap(), "--transport", "inproc"]);
        assert_eq!(code, Some(2), "{name}: {t}");
        assert!(t.contains(&format!("truncated after tick {last}")) && !t.contains("identical"), "{name}: {t}");
        let (code, t) = cmd(&["log", cut.to_str().unwrap()]);
        assert_eq!(code, Some(2), "{name}: {t}");
        assert!(t.contains(&format!("truncated after tick {last}")), "{name}: {t}");
    }
    // A record altered with its CRC intact is caught by the trailer's digest.
    let mut changed = good.clone();
    let at = header + 3 * tick + 13 + 8; // inside tick 3's sensor payload
    changed[at] ^= 0x01;
    let crc = crc32fast::hash(&changed[header + 3 * tick..header + 3 * tick + 13 + 224]);
    changed[header + 3 * tick + 13 + 224..header + 3 * tick + 13 + 228].copy_from_slice(&crc.to_le_bytes());
    let p = dir.path().join("changed.fplog");
    std::fs::write(&p, &changed).unwrap();
    let (code, t) = cmd(&["log", p.to_str().unwrap()]);
    assert!(code == Some(2) && t.contains("trailer's SHA-256"), "{t}");
}

#[test]
fn an_interrupted_runs_log_says_so_in_its_trailer() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("run.fplog");
    let args = recording_run(dir.path(), 100_000.0, &log);
    let child = spawn(&args.iter().map(String::as_str).collect::<Vec<_>>());
    std::thread::sleep(Duration::from_millis(1500));
    signal(child.id(), libc::SIGINT);
    let (status, _, _, err) = wait_exit(child, Duration::from_secs(30));
    assert_eq!(status.code(), Some(130), "{err}");
    let (code, t) = cmd(&["log", log.to_str().unwrap()]);
    assert!(code == Some(0) && t.contains("run ended          interrupted"), "{t}");
    let (code, t) = cmd(&["replay", log.to_str().unwrap(), "--transport", "inproc"]);
    assert!(code == Some(0) && t.contains("the recorded run interrupted after them"), "{t}");
    assert!(!Path::new(&format!("{}.partial", log.display())).exists());
}
