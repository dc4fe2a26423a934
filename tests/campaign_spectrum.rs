//! The disturbance spectrum as a campaign kind (issue 13 item 5): a
//! `kind = "spectrum"` campaign file runs through `finepoint campaign` with
//! the closed-loop campaign's seeds and dispersion draw; shards 0/2 and 1/2
//! merged equal the unsharded run (summary.json apart from `throughput`,
//! trials.jsonl line for line, spectrum.csv and trials.csv byte for byte);
//! `--trial K` reproduces line K; a trial with an impossible dispersion is
//! recorded and the campaign exits non-zero; merge refuses a closed-loop
//! shard mixed with a spectrum shard; `finepoint disturbances` is the same
//! campaign over the default scenario (the shipped
//! configs/campaigns/disturbance-spectrum.toml gives its very files).

use std::path::{Path, PathBuf};
mod campaign_common;
use campaign_common::*;

/// A small spectrum campaign: 5 trials of 2 orbital periods at 1 Hz.
fn spectrum_campaign(dir: &Path, cg_offset_m: f64) -> PathBuf {
    let file = dir.join("spec.toml");
    let body = format!(
        r#"name = "spec"
kind = "spectrum"
scenario = "{}"
seed = 11
trials_per_level = 5
[orbit]
[spacecraft]
cg_offset_m = {cg_offset_m}
[spectrum]
periods = 2.0
"#,
        repo("configs/paper-demo.toml").display()
    );
    std::fs::write(&file, body).unwrap();
    file
}

fn bytes(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

#[test]
fn spectrum_shards_merge_into_the_unsharded_run_and_one_trial_reruns_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let file = spectrum_campaign(tmp.path(), 0.02);
    let whole = tmp.path().join("whole");
    let o = run_campaign(&file, &whole, &["--jobs", "2"]);
    assert!(o.status.success(), "{}", text(&o));
    for shard in ["0/2", "1/2"] {
        let dir = tmp.path().join(format!("shard-{}", &shard[..1]));
        let o = run_campaign(&file, &dir, &["--shard", shard, "--jobs", "1"]);
        assert!(o.status.success(), "{}", text(&o));
    }
    let (s0, s1) = (tmp.path().join("shard-0"), tmp.path().join("shard-1"));
    // A shard holds its own slice: trials 0, 2, 4 and 1, 3, and says so.
    assert_eq!(lines(&s0).len(), 3);
    assert_eq!(lines(&s1).len(), 2);
    assert_eq!(json(&s1.join("summary.json"))["shard"], serde_json::json!([1, 2]));
    assert!(std::fs::read_to_string(s1.join("spectrum.svg")).unwrap().contains("shard 1/2"));
    assert!(json(&whole.join("summary.json")).get("shard").is_none(), "the whole campaign is no shard");
    let merged = tmp.path().join("merged");
    let o = finepoint(&["campaign", "merge", s1.to_str().unwrap(), s0.to_str().unwrap(), "--out", merged.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let all = lines(&whole);
    assert_eq!(all.len(), 5);
    assert_eq!(lines(&merged), all, "merged trials.jsonl differs from the unsharded run");
    assert_eq!(summary_without_throughput(&merged), summary_without_throughput(&whole));
    for f in ["spectrum.csv", "trials.csv", "envelope.bin"] {
        assert!(bytes(&merged, f) == bytes(&whole, f), "merged {f} differs from the unsharded run");
    }
    // The merge is of this kind's outputs, not a copy of one shard's.
    assert!(bytes(&s0, "spectrum.csv") != bytes(&whole, "spectrum.csv"));

    // The envelope is the max over the trials, and names the trial that makes it.
    let s = summary_without_throughput(&whole);
    assert_eq!((s["campaign"].as_str(), s["trials"].as_u64(), s["failed"].as_u64()), (Some("spec"), Some(5), Some(0)));
    let rec: Vec<serde_json::Value> = all.iter().map(|l| serde_json::from_str(l).unwrap()).collect();
    let peaks: Vec<f64> = rec.iter().map(|r| r["metrics"]["peak_asd_unm_per_rthz"].as_f64().unwrap()).collect();
    let env_peak = s["peak_asd_unm_per_rthz"].as_f64().unwrap();
    let by = s["peak_trial"].as_u64().unwrap() as usize;
    assert!(peaks.iter().all(|p| *p <= env_peak * (1.0 + 1e-12)), "{peaks:?} vs {env_peak}");
    assert!((peaks[by] / env_peak - 1.0).abs() < 1e-12, "trial {by}'s own peak {} vs envelope {env_peak}", peaks[by]);
    // f_orb is the mean of the trials' own 1/T (400–600 km: 92.6–96.7 min).
    let f_mean = rec.iter().map(|r| r["metrics"]["orbital_frequency_hz"].as_f64().unwrap()).sum::<f64>() / 5.0;
    assert!((s["orbital_frequency_hz"].as_f64().unwrap() / f_mean - 1.0).abs() < 1e-12);
    assert!((1.72e-4..1.81e-4).contains(&f_mean), "{f_mean}");
    // Different trials are different draws, each 2 cm CG offset.
    assert_ne!(rec[0]["seed"], rec[1]["seed"]);
    assert_ne!(rec[0]["dispersed"]["orbit"], rec[1]["dispersed"]["orbit"]);
    for r in &rec {
        let cg: Vec<f64> = r["dispersed"]["cg_offset_m"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert!((cg.iter().map(|c| c * c).sum::<f64>().sqrt() - 0.02).abs() < 1e-12, "CG offset {cg:?} is not 2 cm");
    }
    let manifest = json(&whole.join("campaign.json"));
    assert_eq!(manifest["kind"], "spectrum");
    assert!(json(&whole.join("summary.json"))["throughput"]["ticks_per_s"].as_f64().unwrap() > 0.0);

    // `--trial 3` alone reproduces line 3, and writes its own spectrum.
    let one = tmp.path().join("one");
    let o = run_campaign(&file, &one, &["--trial", "3"]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(lines(&one), vec![all[3].clone()]);
    let own = std::fs::read_to_string(one.join("trial-3/spectrum.csv")).unwrap();
    let own_peak =
        own.lines().skip(2).map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap()).fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(own_peak, peaks[3], "trial 3's own spectrum peaks at its line's peak");
    // Rerun beside the campaign's own outputs: its trials.jsonl stays whole,
    // the line goes into trial-3/.
    let before = bytes(&whole, "trials.jsonl");
    let o = run_campaign(&file, &whole, &["--trial", "3"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(bytes(&whole, "trials.jsonl") == before, "the campaign's trials.jsonl was rewritten by the rerun");
    assert_eq!(lines(&whole.join("trial-3")), vec![all[3].clone()]);

    // Merge refuses a missing shard and a duplicated one.
    let bad = tmp.path().join("bad");
    let o = finepoint(&["campaign", "merge", s0.to_str().unwrap(), "--out", bad.to_str().unwrap()]);
    assert!(!o.status.success() && text(&o).contains("missing"), "{}", text(&o));
    let o = finepoint(&["campaign", "merge", s0.to_str().unwrap(), s0.to_str().unwrap(), "--out", bad.to_str().unwrap()]);
    assert!(!o.status.success() && text(&o).contains("twice"), "{}", text(&o));
}

#[test]
fn both_kinds_draw_trial_k_the_same_world() {
    // The same seed and dispersions over the same base scenario: trial K of
    // a spectrum campaign flies the orbit, epoch, inertia and CG of trial K
    // of a closed-loop campaign (one draw implementation).
    let tmp = tempfile::tempdir().unwrap();
    let spec = spectrum_campaign(tmp.path(), 0.02);
    let closed = tmp.path().join("closed.toml");
    let body = std::fs::read_to_string(&spec)
        .unwrap()
        .replace("name = \"spec\"", "name = \"closed\"")
        .replace("kind = \"spectrum\"\n", "warmup_s = 0.0\nmeasure_s = 2.0\n")
        .replace("[spectrum]\nperiods = 2.0\n", "");
    std::fs::write(&closed, body).unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let o = run_campaign(&spec, &a, &["--trial", "4"]);
    assert!(o.status.success(), "{}", text(&o));
    let o = run_campaign(&closed, &b, &["--trial", "4", "--transport", "direct"]);
    assert!(o.status.success(), "{}", text(&o));
    let (x, y): (serde_json::Value, serde_json::Value) =
        (serde_json::from_str(&lines(&a)[0]).unwrap(), serde_json::from_str(&lines(&b)[0]).unwrap());
    assert_eq!(x["seed"], y["seed"]);
    for k in ["epoch", "orbit", "inertia_kg_m2", "cg_offset_m"] {
        assert_eq!(x["dispersed"][k], y["dispersed"][k], "{k} differs between the kinds");
    }
}

#[test]
fn an_impossible_dispersion_fails_its_trials_and_the_campaign_exits_non_zero() {
    let tmp = tempfile::tempdir().unwrap();
    // An 8 cm CG offset leaves the 0.3 × 0.2 × 0.1 m box whenever its z
    // component exceeds 5 cm: those trials' dispersion is impossible.
    let file = spectrum_campaign(tmp.path(), 0.08);
    let out = tmp.path().join("out");
    let o = run_campaign(&file, &out, &["--trials", "8"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let rec: Vec<serde_json::Value> = lines(&out).iter().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(rec.len(), 8);
    let half = [0.15, 0.1, 0.05];
    let mut failed = 0;
    for r in &rec {
        let cg: Vec<f64> = r["dispersed"]["cg_offset_m"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let outside = cg.iter().zip(half).any(|(c, h)| c.abs() > h);
        assert_eq!(r["status"] == "failed", outside, "{r}");
        if outside {
            failed += 1;
            let reason = r["reason"].as_str().unwrap();
            assert!(reason.contains("invalid dispersion") && reason.contains("true_spacecraft.cg_offset_m"), "{reason}");
        }
    }
    assert!(failed > 0 && failed < 8, "{failed} of 8 failed: pick a seed with both");
    let s = summary_without_throughput(&out);
    assert_eq!((s["trials"].as_u64(), s["failed"].as_u64()), (Some(8), Some(failed)));
    // Only the trials that ran are in trials.csv and in the envelope.
    let rows = std::fs::read_to_string(out.join("trials.csv")).unwrap().lines().count() - 1;
    assert_eq!(rows as u64, 8 - failed);
    let by = s["peak_trial"].as_u64().unwrap() as usize;
    assert_eq!(rec[by]["status"], "ok");
}

#[test]
fn merge_refuses_a_closed_loop_shard_mixed_with_a_spectrum_shard() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = spectrum_campaign(tmp.path(), 0.02);
    let closed = tmp.path().join("closed.toml");
    std::fs::write(
        &closed,
        format!(
            "name = \"spec\"\nscenario = \"{}\"\nseed = 11\ntrials_per_level = 5\nwarmup_s = 0.0\nmeasure_s = 2.0\n",
            repo("configs/lqr-baseline.toml").display()
        ),
    )
    .unwrap();
    let (a, b) = (tmp.path().join("shard-0"), tmp.path().join("shard-1"));
    let o = run_campaign(&spec, &a, &["--shard", "0/2"]);
    assert!(o.status.success(), "{}", text(&o));
    let o = run_campaign(&closed, &b, &["--shard", "1/2", "--transport", "direct"]);
    assert!(o.status.success(), "{}", text(&o));
    let merged = tmp.path().join("merged");
    for (x, y) in [(&a, &b), (&b, &a)] {
        let o = finepoint(&["campaign", "merge", x.to_str().unwrap(), y.to_str().unwrap(), "--out", merged.to_str().unwrap()]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(2), "{t}");
        assert!(t.contains("spectrum") && t.contains("closed_loop") && !t.contains("panicked"), "{t}");
    }
    assert!(!merged.join("summary.json").exists());
}

#[test]
fn kind_specific_keys_are_validated_naming_file_key_and_allowed_values() {
    let tmp = tempfile::tempdir().unwrap();
    let file = spectrum_campaign(tmp.path(), 0.02);
    let text0 = std::fs::read_to_string(&file).unwrap();
    let cases = [
        (text0.replace("kind = \"spectrum\"", "kind = \"spectral\""), vec!["kind", "closed_loop", "spectrum"]),
        (format!("{text0}[initial]\nattitude_sigma_arcsec = 1.0\n"), vec!["initial", "kind = \"closed_loop\""]),
        (text0.replace("seed = 11", "seed = 11\nwarmup_s = 10.0"), vec!["warmup_s", "kind = \"spectrum\""]),
        (format!("{text0}[[sweep]]\nkey = \"seed\"\nvalues = [1.0]\n"), vec!["sweep", "kind = \"spectrum\""]),
        (text0.replace("periods = 2.0", "periods = 0.5"), vec!["spectrum.periods", "[1, 1000]"]),
        (text0.replace("periods = 2.0", "period = 2.0"), vec!["unknown field `period`", "periods"]),
        (text0.replace("kind = \"spectrum\"\n", ""), vec!["spectrum", "kind = \"closed_loop\""]),
    ];
    for (body, needles) in cases {
        std::fs::write(&file, &body).unwrap();
        let o = run_campaign(&file, &tmp.path().join("o"), &[]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(2), "accepted or wrong code:\n{body}\n{t}");
        for n in needles.iter().chain(&["spec.toml"]) {
            assert!(t.contains(n), "expected {n:?} in: {t}");
        }
        assert!(!t.contains("panicked"), "{t}");
    }
}

#[test]
fn disturbances_is_the_shipped_spectrum_campaign() {
    let shipped = repo("configs/campaigns/disturbance-spectrum.toml");
    let v: toml::Value = toml::from_str(&std::fs::read_to_string(&shipped).unwrap()).unwrap();
    // PHYSICS.md's spectrum campaign: the text's dispersion, 10 periods at 1 Hz.
    assert_eq!(v["kind"].as_str(), Some("spectrum"));
    let o = &v["orbit"];
    assert_eq!((o["altitude_min_km"].as_float(), o["altitude_max_km"].as_float()), (Some(400.0), Some(600.0)));
    assert_eq!(o["eccentricity_max"].as_float(), Some(0.03));
    assert_eq!(v["spacecraft"]["cg_offset_m"].as_float(), Some(0.02));
    assert_eq!((v["spectrum"]["periods"].as_float(), v["spectrum"]["sample_rate_hz"].as_float()), (Some(10.0), Some(1.0)));
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("campaign"), tmp.path().join("disturbances"));
    let o = run_campaign(&shipped, &a, &["--trials", "3"]);
    assert!(o.status.success(), "{}", text(&o));
    let o = finepoint(&["disturbances", "--trials", "3", "--seed", "1", "--out", b.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    for f in ["spectrum.csv", "trials.csv", "trials.jsonl", "envelope.bin"] {
        assert!(bytes(&a, f) == bytes(&b, f), "{f}: the shortcut differs from the campaign file");
    }
    let s = summary_without_throughput(&a);
    assert_eq!(s["study_check"]["passed"], true, "{s}");
    assert!(s["asd_units"].as_str().unwrap().contains("√2"));
}
