//! SIGINT and SIGTERM in the commands that hold no node processes of their
//! own but run for minutes: `campaign` (trials in parallel, each a closed
//! loop) and `disturbances` (the spectrum Monte Carlo). The signal is
//! honoured within a generous bound; the trials that finished are written
//! (a campaign's manifest says it was interrupted, and a merge refuses such
//! a shard); the exit code is 130 / 143.

mod support;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use support::*;

/// A campaign of many short LQR trials (30 s each, 1 Hz, 0.1 s plant steps).
fn long_campaign(dir: &Path) -> PathBuf {
    let file = dir.join("long.toml");
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/lqr-baseline.toml");
    let body = format!(
        "name = \"long\"\nscenario = \"{}\"\nseed = 3\ntrials_per_level = 100000\nwarmup_s = 0.0\nmeasure_s = 30.0\n",
        base.display()
    );
    std::fs::write(&file, body).unwrap();
    file
}

fn lines(path: &Path) -> usize {
    std::fs::read_to_string(path).map(|t| t.lines().count()).unwrap_or(0)
}

#[test]
fn sigint_stops_a_campaign_and_keeps_the_finished_trials() {
    let dir = tempfile::tempdir().unwrap();
    let file = long_campaign(dir.path());
    let out = dir.path().join("shard");
    let child = spawn(&["campaign", file.to_str().unwrap(), "--shard", "0/2", "--jobs", "2", "--out", out.to_str().unwrap()]);
    std::thread::sleep(Duration::from_millis(2500));
    let sent = Instant::now();
    signal(child.id(), libc::SIGINT);
    let (status, _, _, err) = wait_exit(child, Duration::from_secs(20));
    let took = sent.elapsed();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(took < Duration::from_secs(2), "took {took:?} to stop");
    assert!(err.contains("campaign interrupted") && err.contains("interrupted by SIGINT/SIGTERM"), "{err}");
    let done = lines(&out.join("trials.jsonl"));
    assert!(done > 0 && done < 50_000, "{done} trials written");
    let manifest: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("campaign.json")).unwrap()).unwrap();
    assert_eq!(manifest["interrupted_after"].as_u64(), Some(done as u64), "{manifest}");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["trials"].as_u64(), Some(done as u64), "{summary}");
    assert_eq!(
        summary["interrupted_after"].as_u64(),
        Some(done as u64),
        "summary.json does not say it was interrupted: {summary}"
    );
    // The interrupted shard is refused by a merge, by name.
    let merged = dir.path().join("merged");
    let o = finepoint().args(["campaign", "merge", out.to_str().unwrap(), "--out", merged.to_str().unwrap()]).output().unwrap();
    let text = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(text.contains("interrupted"), "{text}");
}

#[test]
fn sigterm_stops_a_single_trial_rerun_with_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("one.toml");
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/lqr-baseline.toml");
    // One trial of 10⁵ s: far longer than the test.
    std::fs::write(
        &file,
        format!(
            "name = \"one\"\nscenario = \"{}\"\nseed = 3\ntrials_per_level = 1\nwarmup_s = 0.0\nmeasure_s = 100000.0\n",
            base.display()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let child = spawn(&["campaign", file.to_str().unwrap(), "--trial", "0", "--out", out.to_str().unwrap()]);
    std::thread::sleep(Duration::from_millis(1500));
    let sent = Instant::now();
    signal(child.id(), libc::SIGTERM);
    let (status, _, _, err) = wait_exit(child, Duration::from_secs(20));
    assert_eq!(status.code(), Some(143), "{err}");
    assert!(sent.elapsed() < Duration::from_secs(2), "took {:?}", sent.elapsed());
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("trial-0/summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "interrupted", "{s}");
    let ticks = s["ticks"].as_u64().unwrap();
    assert!(ticks > 0 && ticks < 100_000, "{ticks}");
    assert_eq!(lines(&out.join("trial-0/trajectory.csv")) as u64, ticks + 1, "every finished tick, streamed");
    assert!(!out.join("trials.jsonl").exists(), "an interrupted trial is no result");
}

#[test]
fn sigint_stops_the_disturbance_spectrum_and_writes_the_trials_done() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    let child = spawn(&["disturbances", "--trials", "100000", "--seed", "1", "--out", out.to_str().unwrap()]);
    std::thread::sleep(Duration::from_millis(1500));
    let sent = Instant::now();
    signal(child.id(), libc::SIGINT);
    let (status, _, _, err) = wait_exit(child, Duration::from_secs(20));
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(sent.elapsed() < Duration::from_secs(1), "took {:?}", sent.elapsed());
    assert!(err.contains("disturbances interrupted"), "{err}");
    let rows = lines(&out.join("trials.csv"));
    assert!(rows > 1 && rows < 100_001, "{rows} rows");
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["trials"].as_u64(), Some(rows as u64 - 1), "{s}");
    assert_eq!(s["trials_requested"].as_u64(), Some(100_000), "{s}");
    assert_eq!(s["interrupted"], true, "{s}");
}

#[test]
fn sigterm_stops_a_spectrum_campaign_shard_and_merge_refuses_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("spec.toml");
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml");
    std::fs::write(
        &file,
        format!("name = \"spec\"\nkind = \"spectrum\"\nscenario = \"{}\"\nseed = 3\ntrials_per_level = 100000\n[orbit]\n[spacecraft]\n", base.display()),
    )
    .unwrap();
    let out = dir.path().join("shard");
    let child = spawn(&["campaign", file.to_str().unwrap(), "--shard", "1/2", "--jobs", "2", "--out", out.to_str().unwrap()]);
    std::thread::sleep(Duration::from_millis(2500));
    let sent = Instant::now();
    signal(child.id(), libc::SIGTERM);
    let (status, _, _, err) = wait_exit(child, Duration::from_secs(20));
    assert_eq!(status.code(), Some(143), "{err}");
    assert!(sent.elapsed() < Duration::from_secs(2), "took {:?} to stop", sent.elapsed());
    assert!(err.contains("campaign interrupted"), "{err}");
    let done = lines(&out.join("trials.jsonl"));
    assert!(done > 0 && done < 50_000, "{done} trials written");
    let manifest: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("campaign.json")).unwrap()).unwrap();
    assert_eq!(manifest["interrupted_after"].as_u64(), Some(done as u64), "{manifest}");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!((summary["trials"].as_u64(), summary["interrupted"].as_bool()), (Some(done as u64), Some(true)), "{summary}");
    let merged = dir.path().join("merged");
    let o = finepoint().args(["campaign", "merge", out.to_str().unwrap(), "--out", merged.to_str().unwrap()]).output().unwrap();
    let text = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(text.contains("interrupted"), "{text}");
}
