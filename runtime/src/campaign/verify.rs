//! Merge's check of a shard against the plan its campaign.json carries:
//! the plan rebuilds to the shard's campaign digest; every trial line's
//! index belongs to the shard and its level, seed, sensing, sweep values
//! and dispersion are the ones the plan draws for that index; and
//! trials.jsonl is the file campaign.json was sealed with (its SHA-256).

use super::draw::draw_trial;
use super::merge_error::MergeError;
use super::plan::Plan;
use super::report::{sha256_hex, Manifest};
use super::trial::TrialRecord;
use super::{CampaignError, Kind};
use serde_json::Value;
use std::path::Path;

/// The plan of a shard's manifest, rebuilt and checked against its digest.
pub(super) fn shard_plan(dir: &Path, m: &Manifest) -> Result<Plan, CampaignError> {
    let path = dir.join("campaign.json");
    let what = "`plan` (what its trials were drawn from)";
    let source = m.plan.as_ref().ok_or_else(|| MergeError::Unsealed { dir: dir.to_path_buf(), what })?;
    let plan = Plan::from_source(source, &path)
        .map_err(|e| MergeError::Manifest { path: path.clone(), message: format!("its `plan` does not load: {e}") })?;
    if plan.digest != m.digest {
        let message = format!("its `plan` has digest {:.12}…, not the campaign's {:.12}… (edited)", plan.digest, m.digest);
        return Err(MergeError::Manifest { path, message }.into());
    }
    Ok(plan)
}

/// Refuse a trials.jsonl (`bytes`) that is not the one `m` was sealed with.
pub(super) fn check_seal(dir: &Path, m: &Manifest, bytes: &[u8]) -> Result<(), MergeError> {
    let what = "`trials_sha256` (the digest of its trials.jsonl)";
    let recorded = m.trials_sha256.as_ref().ok_or_else(|| MergeError::Unsealed { dir: dir.to_path_buf(), what })?;
    let found = sha256_hex(bytes);
    if &found != recorded {
        return Err(MergeError::Seal { dir: dir.to_path_buf(), found, recorded: recorded.clone() });
    }
    Ok(())
}

/// The fields of trial `index`'s line that the plan alone determines, as
/// the run writes them.
fn expected(plan: &Plan, index: u64) -> Value {
    let level = plan.level_of(index);
    let mut rec = TrialRecord::pending(index, level, &plan.levels[level].info);
    if let Ok(scn) = &plan.levels[level].scenario {
        let (scn, dispersed) = draw_trial(plan, scn, index);
        (rec.seed, rec.dispersed) = (scn.seed, Some(dispersed));
    }
    // Through text, as the line went: the same parse of the same digits.
    let text = serde_json::to_string(&rec).expect("trial records serialise");
    serde_json::from_str(&text).expect("a serialised record parses")
}

/// The first leaf (dotted path) where `found` and `want` differ.
fn first_difference(path: &str, found: &Value, want: &Value) -> Option<(String, String, String)> {
    let join = |k: &str| if path.is_empty() { k.to_string() } else { format!("{path}.{k}") };
    match (found, want) {
        (Value::Object(a), Value::Object(b)) => {
            let null = &Value::Null;
            b.keys().chain(a.keys()).find_map(|k| first_difference(&join(k), a.get(k).unwrap_or(null), b.get(k).unwrap_or(null)))
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            a.iter().zip(b).enumerate().find_map(|(i, (x, y))| first_difference(&format!("{path}[{i}]"), x, y))
        }
        _ => (found != want).then(|| (path.to_string(), found.to_string(), want.to_string())),
    }
}

/// Check line `line` (1-based) of shard `[i, n]` in `dir`; returns its index.
pub(super) fn check_line(dir: &Path, plan: &Plan, [i, n]: [u64; 2], line: usize, text: &str) -> Result<u64, CampaignError> {
    let path = dir.join("trials.jsonl");
    let bad = |message: String| CampaignError::TrialLine { path: path.clone(), line, message };
    let v: Value = serde_json::from_str(text).map_err(|e| bad(e.to_string()))?;
    let index = v.get("index").and_then(Value::as_u64).ok_or_else(|| bad("no trial `index`".into()))?;
    if index >= plan.trials() {
        return Err(bad(format!("trial {index} is not in the campaign (trials 0..{})", plan.trials())));
    }
    if index % n != i {
        let message = format!("line {line}: trial {index} does not belong to shard {i}/{n}");
        return Err(MergeError::Incomplete { dir: dir.to_path_buf(), message }.into());
    }
    let want = expected(plan, index);
    let mut fields = vec!["level", "seed", "dispersed"];
    if plan.file.kind == Kind::ClosedLoop {
        fields.extend(["sensing_per_axis_arcsec", "sweep"]);
    }
    for f in fields {
        let (found, wanted) = (v.get(f).unwrap_or(&Value::Null), want.get(f).unwrap_or(&Value::Null));
        if let Some((field, found, expected)) = first_difference(f, found, wanted) {
            return Err(MergeError::Line { dir: dir.to_path_buf(), line, index, field, found, expected }.into());
        }
    }
    Ok(index)
}
