//! Issue 25, item 1: `campaign merge` checks every line of every shard —
//! its seed, level and dispersion are the ones the campaign draws for its
//! index, and trials.jsonl is the file its campaign.json was sealed with
//! (campaign.json is written last, carrying its SHA-256). An edited metric,
//! an edited seed, a line of another campaign and a manifest without the
//! seal are each refused with exit 2, naming the shard, the line and the
//! field; untouched shards still merge.

use std::path::{Path, PathBuf};
mod campaign_common;
use campaign_common::*;

/// 2 trials of 10 s of LQR with a dispersed orbit and initial error, seed `seed`.
fn campaign(dir: &Path, seed: u64) -> PathBuf {
    let file = dir.join(format!("c{seed}.toml"));
    let body = format!(
        "name = \"integrity\"\nscenario = \"{}\"\nseed = {seed}\ntrials_per_level = 2\nwarmup_s = 2.0\nmeasure_s = 8.0\n[orbit]\n[initial]\nattitude_sigma_arcsec = 1.0\n",
        repo("configs/lqr-baseline.toml").display()
    );
    std::fs::write(&file, body).unwrap();
    file
}

fn shards(file: &Path, root: &Path) -> [PathBuf; 2] {
    [0, 1].map(|i| {
        let dir = root.join(format!("shard-{i}"));
        let o = run_campaign(file, &dir, &["--shard", &format!("{i}/2"), "--transport", "direct"]);
        assert!(o.status.success(), "{}", text(&o));
        dir
    })
}

fn merge(s: &[PathBuf; 2], out: &Path) -> std::process::Output {
    finepoint(&["campaign", "merge", s[0].to_str().unwrap(), s[1].to_str().unwrap(), "--out", out.to_str().unwrap()])
}

/// Rewrite shard `dir`'s only line with `edit` applied to it.
fn edit_line(dir: &Path, edit: impl Fn(&mut serde_json::Value)) {
    let mut v: serde_json::Value = serde_json::from_str(&lines(dir)[0]).unwrap();
    edit(&mut v);
    std::fs::write(dir.join("trials.jsonl"), format!("{}\n", serde_json::to_string(&v).unwrap())).unwrap();
}

fn assert_refused(o: &std::process::Output, needles: &[&str]) {
    let t = text(o);
    assert_eq!(o.status.code(), Some(2), "merge was not refused with exit 2: {t}");
    for n in needles {
        assert!(t.contains(n), "expected {n:?} in: {t}");
    }
}

#[test]
fn merge_refuses_edited_and_foreign_lines_naming_shard_line_and_field() {
    let tmp = tempfile::tempdir().unwrap();
    let s = shards(&campaign(tmp.path(), 3), tmp.path());
    let out = tmp.path().join("merged");
    let o = merge(&s, &out);
    assert!(o.status.success(), "untouched shards do not merge: {}", text(&o));
    // Into one of its shards: refused, the shard untouched.
    let before = std::fs::read(s[0].join("trials.jsonl")).unwrap();
    assert_refused(&merge(&s, &s[0]), &["`--out`", "would overwrite it"]);
    assert_eq!(std::fs::read(s[0].join("trials.jsonl")).unwrap(), before);
    let saved = std::fs::read(s[1].join("trials.jsonl")).unwrap();
    let restore = || std::fs::write(s[1].join("trials.jsonl"), &saved).unwrap();
    let shard1 = s[1].display().to_string();

    // One edited metric: only the seal can tell.
    edit_line(&s[1], |v| v["metrics"]["rms_los_arcsec"] = serde_json::json!(0.001));
    assert_refused(&merge(&s, &out), &[&shard1, "trials.jsonl", "SHA-256"]);
    restore();

    // An edited seed, and an edited dispersion: named by line and field.
    edit_line(&s[1], |v| v["seed"] = serde_json::json!(v["seed"].as_u64().unwrap() + 1));
    assert_refused(&merge(&s, &out), &[&shard1, "line 1", "`seed`"]);
    restore();
    edit_line(&s[1], |v| v["dispersed"]["orbit"]["eccentricity"] = serde_json::json!(0.01));
    assert_refused(&merge(&s, &out), &[&shard1, "line 1", "`dispersed.orbit.eccentricity`"]);
    restore();

    // A line of another campaign (another seed) in its place.
    let other = tmp.path().join("other");
    std::fs::create_dir(&other).unwrap();
    let t = shards(&campaign(&other, 4), &other);
    std::fs::copy(t[1].join("trials.jsonl"), s[1].join("trials.jsonl")).unwrap();
    assert_refused(&merge(&s, &out), &[&shard1, "line 1", "`seed`"]);
    restore();

    // A manifest without the seal (an older finepoint's, or hand-made).
    let path = s[1].join("campaign.json");
    let mut m = json(&path);
    m.as_object_mut().unwrap().remove("trials_sha256");
    std::fs::write(&path, serde_json::to_string(&m).unwrap()).unwrap();
    assert_refused(&merge(&s, &out), &[&shard1, "trials_sha256"]);
}
