//! The campaign traps of issue 26, closed: `--trial K` beside a campaign
//! run with `--trials 3` reruns that campaign's trial K (its line bit for
//! bit, measured after the campaign's warmup, named as trial and level) and
//! refuses a contradicting `--trials`; a shard's outputs say "shard i/n"
//! (table, plot title, summary.json) and a merge lists each shard's own
//! jobs rather than their sum; `campaign` given a scenario file says so.
//!
//! Seen failing: with the campaign.json read-back removed (`--trial 2`
//! then reruns trial 2 of the file's 2 trials per level, level 1, and
//! writes its line over the campaign's trials.jsonl), the rerun test went
//! red.

mod campaign_common;
use campaign_common::*;
use std::path::{Path, PathBuf};

/// 2 levels, the file's 2 trials per level, 10 s warmup + 30 s measured (LQR: quick).
fn campaign(dir: &Path) -> PathBuf {
    let file = dir.join("small.toml");
    let body = format!(
        "name = \"small\"\nscenario = \"{}\"\nseed = 7\ntrials_per_level = 2\nwarmup_s = 10.0\nmeasure_s = 30.0\n\
         [orbit]\n[spacecraft]\n[[sweep]]\nkey = \"telescope.noise.sigma_arcsec\"\nvalues = [0.5, 0.05]\n",
        repo("configs/lqr-baseline.toml").display()
    );
    std::fs::write(&file, body).unwrap();
    file
}

fn stdout(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).to_string()
}

#[test]
fn a_trial_rerun_is_the_campaigns_trial_or_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let file = campaign(tmp.path());
    let out = tmp.path().join("c");
    let o = run_campaign(&file, &out, &["--trials", "3", "--jobs", "2"]);
    assert!(o.status.success(), "{}", text(&o));
    let all = lines(&out);
    assert_eq!(all.len(), 6, "2 levels × 3 trials");

    // Trial 2 of `--trials 3` is level 0's last; under the file's 2 per
    // level it would be level 1's first (another telescope noise).
    let o = run_campaign(&file, &out, &["--trial", "2"]);
    assert!(o.status.success(), "{}", text(&o));
    let rerun = lines(&out.join("trial-2"));
    assert_eq!(rerun, vec![all[2].clone()], "--trial 2 is not the campaign's trial 2");
    let (a, b): (serde_json::Value, serde_json::Value) =
        (serde_json::from_str(&rerun[0]).unwrap(), serde_json::from_str(&all[2]).unwrap());
    assert_eq!(
        a["metrics"]["rms_los_arcsec"].as_f64().unwrap().to_bits(),
        b["metrics"]["rms_los_arcsec"].as_f64().unwrap().to_bits()
    );
    assert_eq!(lines(&out), all, "the rerun replaced the campaign's trials.jsonl");
    let s = stdout(&o);
    assert!(s.contains("trial 2 of 6, level 0 (telescope.noise.sigma_arcsec = 0.5)"), "{s}");
    let summary = json(&out.join("trial-2/summary.json"));
    assert_eq!(summary["pointing"]["settled_after_s"].as_f64(), Some(10.0), "the rerun measures from the campaign's warmup_s");
    assert_eq!(summary["scenario"].as_str(), Some("small-trial-2"));

    // A contradicting --trials is refused (exit 2), naming the recorded count.
    let o = run_campaign(&file, &out, &["--trial", "2", "--trials", "2"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("ran 3 trials per level"), "{}", text(&o));
}

#[test]
fn shards_say_so_and_a_merge_lists_each_shards_jobs() {
    let tmp = tempfile::tempdir().unwrap();
    let file = campaign(tmp.path());
    let mut dirs = vec![];
    for (i, jobs) in [(0, "2"), (1, "1")] {
        let dir = tmp.path().join(format!("shard-{i}"));
        let o = run_campaign(&file, &dir, &["--shard", &format!("{i}/2"), "--jobs", jobs]);
        assert!(o.status.success(), "{}", text(&o));
        assert!(stdout(&o).starts_with(&format!("small (shard {i}/2, not the whole campaign)")), "{}", stdout(&o));
        assert_eq!(json(&dir.join("summary.json"))["shard"], serde_json::json!([i, 2]));
        let svg = std::fs::read_to_string(dir.join("summary.svg")).unwrap();
        assert!(svg.contains(&format!("shard {i}/2")), "the plot's title does not say which shard");
        dirs.push(dir);
    }
    let merged = tmp.path().join("merged");
    let o = finepoint(&[
        "campaign",
        "merge",
        dirs[0].to_str().unwrap(),
        dirs[1].to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let s = stdout(&o);
    assert!(s.contains("merged from 2 shards"), "{s}");
    assert!(s.contains("shard 0/2: 2 trials") && s.contains("over 2 jobs") && s.contains("over 1 jobs"), "{s}");
    assert!(!s.contains("over 3 jobs"), "the shards' jobs were added up: {s}");
    assert!(json(&merged.join("summary.json")).get("shard").is_none());
}

#[test]
fn a_scenario_file_given_to_campaign_is_named_as_one() {
    let o = finepoint(&["campaign", repo("configs/paper-demo.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("this is a scenario file") && text(&o).contains("finepoint run"), "{}", text(&o));
}
