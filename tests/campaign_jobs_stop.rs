//! Issue 25, items 2 and 3: `--jobs` is refused above 64 × the CPUs (exit 2,
//! before any trial) and capped at the trials to run; a campaign at the
//! bound still stops on SIGTERM; and an iceoryx2 trial that SIGINT stops —
//! while its nodes start or later — is no result: exit 130, no failed line.

mod support;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use support::*;

/// A campaign of `trials` LQR trials of `measure_s` s each (1 Hz).
fn campaign(dir: &Path, trials: u64, measure_s: f64) -> PathBuf {
    let file = dir.join("c.toml");
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/lqr-baseline.toml");
    let body = format!(
        "name = \"c\"\nscenario = \"{}\"\nseed = 3\ntrials_per_level = {trials}\nwarmup_s = 0.0\nmeasure_s = {measure_s}\n",
        base.display()
    );
    std::fs::write(&file, body).unwrap();
    file
}

fn bound() -> usize {
    64 * std::thread::available_parallelism().map_or(1, |n| n.get())
}

#[test]
fn jobs_above_the_bound_are_refused_and_below_it_capped_at_the_trials() {
    let dir = tempfile::tempdir().unwrap();
    let file = campaign(dir.path(), 2, 5.0);
    let out = dir.path().join("out");
    // `-1` is a value of --jobs, refused as one (not an unknown flag).
    let o = finepoint().args(["campaign", file.to_str().unwrap(), "--jobs", "-1"]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.code() == Some(2) && err.contains("'-1' for '--jobs") && !err.contains("unexpected argument"), "{err}");
    for jobs in ["100000".to_string(), (bound() + 1).to_string(), "0".into()] {
        let started = Instant::now();
        let o = finepoint()
            .args(["campaign", file.to_str().unwrap(), "--jobs", &jobs, "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--jobs {jobs}: {err}");
        assert!(err.contains("`--jobs`") && err.contains(&format!("1 to {}", bound())), "--jobs {jobs}: {err}");
        assert!(started.elapsed() < Duration::from_secs(60));
        assert!(!out.join("trials.jsonl").exists(), "--jobs {jobs} ran trials");
    }
    let jobs = bound().to_string();
    let o =
        finepoint().args(["campaign", file.to_str().unwrap(), "--jobs", &jobs, "--out", out.to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(summary(&out)["throughput"]["jobs"], 2, "--jobs not capped at the 2 trials");
}

#[test]
fn a_campaign_at_the_jobs_bound_stops_on_sigterm() {
    let dir = tempfile::tempdir().unwrap();
    let file = campaign(dir.path(), 100_000, 30.0);
    let out = dir.path().join("out");
    let child = spawn(&[
        "campaign",
        file.to_str().unwrap(),
        "--jobs",
        &bound().to_string(),
        "--transport",
        "inproc",
        "--out",
        out.to_str().unwrap(),
    ]);
    std::thread::sleep(Duration::from_millis(2000));
    let sent = Instant::now();
    signal(child.id(), libc::SIGTERM);
    let (status, _, _, err) = wait_exit(child, Duration::from_secs(60));
    eprintln!("--jobs {}: stopped {:?} after SIGTERM", bound(), sent.elapsed());
    assert_eq!(status.code(), Some(143), "{err}");
    assert!(sent.elapsed() < Duration::from_secs(20), "took {:?} to stop", sent.elapsed());
}

/// `campaign FILE --transport ipc --out OUT extra…`, sent SIGINT as soon
/// as its node processes exist: its exit status and stderr; nothing of it
/// is left in shared memory.
fn sigint_once_nodes_start(file: &Path, out: &Path, extra: &[&str]) -> (std::process::ExitStatus, String) {
    let mut args = vec!["campaign", file.to_str().unwrap(), "--transport", "ipc", "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let child = spawn(&args);
    let pid = child.id();
    wait_for_nodes(pid);
    signal(pid, libc::SIGINT);
    let (status, _, _, err) = wait_exit(child, Duration::from_secs(30));
    assert_no_shm(pid);
    (status, err)
}

#[test]
fn an_ipc_trial_stopped_by_sigint_is_no_failed_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = campaign(dir.path(), 4, 100_000.0);
    let one = dir.path().join("one");
    let (status, err) = sigint_once_nodes_start(&file, &one, &["--trial", "1"]);
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(!one.join("trials.jsonl").exists(), "an interrupted trial wrote a line: {err}");

    let all = dir.path().join("all");
    let (status, err) = sigint_once_nodes_start(&file, &all, &["--jobs", "2"]);
    assert_eq!(status.code(), Some(130), "{err}");
    let text = std::fs::read_to_string(all.join("trials.jsonl")).unwrap_or_default();
    assert!(!text.contains("\"failed\""), "an interrupted trial is recorded as failed: {text}");
}
