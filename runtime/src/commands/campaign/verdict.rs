//! What `finepoint campaign` prints and hands CI: the per-level table
//! (numbers as people read them), the JUnit suite with one case per trial,
//! and the `--require-pass-rate` verdict.

use crate::campaign::{below_pass_rate, CampaignSummary, TrialRecord, Work};
use crate::junit::{TestCase, TestSuite};
use crate::numfmt::readable;
use std::collections::BTreeMap;

/// Print the campaign's one-line result and its per-level table.
/// `merged`: the shards' own work when `s` is a merge (each ran on its own,
/// so their jobs and times are listed, not added up).
pub(super) fn print_summary(s: &CampaignSummary, work: &Work, merged: &[([u64; 2], Work)]) {
    let t = work.throughput();
    if merged.is_empty() {
        println!(
            "{} — {} trials, {} failed, {:.1} s: {:.2} trials/s, {:.0} ticks/s over {} jobs",
            s.label(),
            s.trials,
            s.failed,
            work.wall_s,
            t.trials_per_s,
            t.ticks_per_s,
            t.jobs
        );
    } else {
        let each: Vec<String> = merged
            .iter()
            .map(|([i, n], w)| format!("shard {i}/{n}: {} trials in {:.1} s over {} jobs", w.trials, w.wall_s, w.jobs))
            .collect();
        println!(
            "{} — {} trials, {} failed, merged from {} shards ({})",
            s.label(),
            s.trials,
            s.failed,
            merged.len(),
            each.join("; ")
        );
    }
    println!(
        "  {:>13} {:>9} {:>4} {:>6} {:>5} {:>13} {:>9} {:>9} {:>9} {:>9} {:>11} {:>10}",
        "sensing/axis″",
        "total″",
        "n",
        "failed",
        "pass",
        "pass 95 % CI",
        "RMS LOS″",
        "min″",
        "max″",
        "+3σ″",
        "LOS/sensing",
        "whole run″"
    );
    let f = |v: Option<f64>| v.map_or("—".to_string(), readable);
    for l in &s.levels {
        let ci = l.pass_wilson95.map_or("—".to_string(), |[a, b]| format!("[{:.3}, {:.3}]", a, b));
        println!(
            "  {:>13} {:>9} {:>4} {:>6} {:>5} {:>13} {:>9} {:>9} {:>9} {:>9} {:>11} {:>10}",
            f(l.sensing_per_axis_arcsec),
            f(l.sensing_total_arcsec),
            l.n,
            l.failed,
            l.pass_fraction.map_or("—".to_string(), |p| format!("{p:.3}")),
            ci,
            f(l.rms_los_arcsec.mean),
            f(l.rms_los_arcsec.min),
            f(l.rms_los_arcsec.max),
            f(l.rms_los_arcsec.upper),
            f(l.pointing_to_sensing.mean),
            f(l.rms_los_whole_arcsec.mean)
        );
    }
}

/// Whether the campaign passes: every trial passed, or with
/// `--require-pass-rate R` every level's pass fraction is at least R (the
/// levels below it are printed).
pub(super) fn passes(s: &CampaignSummary, require_pass_rate: Option<f64>) -> bool {
    match require_pass_rate {
        None => s.failed == 0,
        Some(r) => {
            let below = below_pass_rate(&s.levels, r);
            for line in &below {
                eprintln!("{line}");
            }
            below.is_empty()
        }
    }
}

/// The campaign's JUnit suite: one case per trial line (seed, level and
/// digest as properties; the failure message is the trial's reason, which
/// names the requirement it missed), timed by `times_s` (by trial index).
pub(super) fn junit_suite(name: &str, lines: &[String], times_s: &BTreeMap<u64, f64>, wall_s: f64) -> TestSuite {
    let cases = lines
        .iter()
        .filter_map(|l| serde_json::from_str::<TrialRecord>(l).ok())
        .map(|t| {
            let mut c = TestCase::new(format!("finepoint.campaign.{name}.level-{}", t.level), format!("trial-{}", t.index), 0.0);
            c.time_s = times_s.get(&t.index).copied().unwrap_or(0.0);
            c.properties = vec![
                ("seed".into(), t.seed.to_string()),
                ("level".into(), t.level.to_string()),
                ("digest".into(), t.metrics.as_ref().map(|m| m.digest.clone()).unwrap_or_default()),
            ];
            match (t.failed(), &t.reason) {
                (true, r) => c.failed(r.clone().unwrap_or_else(|| "failed".into())),
                (false, _) => c,
            }
        })
        .collect();
    TestSuite { name: format!("campaign {name}"), time_s: wall_s, cases }
}
