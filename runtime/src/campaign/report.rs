//! A campaign's output directory: trials.jsonl (one line per trial, sorted
//! by index), summary.json, summary.csv, summary.svg and campaign.json (the
//! manifest: digest, shard, levels, raw throughput) that merge reads.

use super::config::Kind;
use super::plan::LevelInfo;
use super::summary::{summarise, CampaignSummary, Throughput, TrialLine};
use super::CampaignError;
use crate::output::{OutputDir, OutputError};
use serde::{Deserialize, Serialize};

/// What a shard ran, for throughput (summed by merge).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Work {
    /// Trials run.
    pub trials: u64,
    /// Simulated ticks run.
    pub ticks: u64,
    /// Wall-clock seconds.
    pub wall_s: f64,
    /// Trials run at once.
    pub jobs: usize,
}

impl Work {
    /// The throughput this work represents.
    pub fn throughput(&self) -> Throughput {
        let per_s = |x: u64| if self.wall_s > 0.0 { x as f64 / self.wall_s } else { 0.0 };
        Throughput { trials_per_s: per_s(self.trials), ticks_per_s: per_s(self.ticks), jobs: self.jobs }
    }
}

/// What a spectrum campaign's summary states besides its trials (merge
/// reads it from the shards' manifests).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpectrumManifest {
    /// Campaign seed.
    pub seed: u64,
    /// Orbital periods per trial.
    pub periods: f64,
    /// Torque sample rate, Hz.
    pub sample_rate_hz: f64,
}

/// campaign.json: identifies the campaign and the slice an output holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Campaign name.
    pub campaign: String,
    /// The campaign's kind (absent in manifests written before kinds: closed loop).
    #[serde(default)]
    pub kind: Kind,
    /// Kind `"spectrum"`: its seed and sampling.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<SpectrumManifest>,
    /// Campaign digest (file, base scenario, trial count).
    pub digest: String,
    /// Trials in the whole campaign.
    pub trials: u64,
    /// `[i, n]` of a shard; null for a whole campaign (or a merge).
    pub shard: Option<[u64; 2]>,
    /// The levels.
    pub levels: Vec<LevelInfo>,
    /// What was run and how long it took.
    pub work: Work,
    /// Set when SIGINT/SIGTERM stopped the run: how many trials had
    /// finished (the outputs hold just those; a merge refuses the shard).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interrupted_after: Option<u64>,
    /// What the campaign's trials are drawn from, so that merge can redraw
    /// every trial and check its line (absent in manifests before issue 25).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plan: Option<PlanSource>,
    /// SHA-256 of the trials.jsonl written beside it (campaign.json is
    /// written after it, last): merge refuses a trials.jsonl that differs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trials_sha256: Option<String>,
}

/// A plan as campaign.json carries it: the parsed campaign file and the
/// resolved base scenario, as TOML (which round-trips every number
/// exactly), and the trials per level. [`super::Plan::from_source`]
/// rebuilds the plan, digest included.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanSource {
    /// The campaign file, parsed and re-serialised.
    pub campaign_toml: String,
    /// The base scenario with every `--set` applied, resolved.
    pub scenario_toml: String,
    /// Trials per level (the file's, or `--trials`).
    pub trials_per_level: u64,
}

/// Lowercase hex SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Write `lines` as trials.jsonl (one per line) and return the manifest
/// that goes beside it, sealed with the file's SHA-256; write that
/// manifest last ([`OutputDir::write_json`] of "campaign.json").
pub fn write_trials(out: &OutputDir, manifest: &Manifest, lines: &[String]) -> Result<Manifest, OutputError> {
    let mut jsonl = lines.join("\n");
    if !jsonl.is_empty() {
        jsonl.push('\n');
    }
    out.write_bytes("trials.jsonl", jsonl.as_bytes())?;
    Ok(Manifest { trials_sha256: Some(sha256_hex(jsonl.as_bytes())), ..manifest.clone() })
}

/// Write every output of `lines` (sorted by index) into `out`; returns the summary.
pub fn write_outputs(out: &OutputDir, manifest: &Manifest, lines: &[String]) -> Result<CampaignSummary, CampaignError> {
    let parsed = parse_lines(lines, &out.path("trials.jsonl"))?;
    let mut summary = summarise(&manifest.campaign, &manifest.levels, &parsed, manifest.work.throughput());
    summary.interrupted_after = manifest.interrupted_after;
    summary.shard = manifest.shard;
    let sealed = write_trials(out, manifest, lines)?;
    out.write_json("summary.json", &summary)?;
    out.write_csv("summary.csv", &summary.csv_rows())?;
    super::figure::write_summary_svg(&summary, &manifest.levels, out)?;
    out.write_json("campaign.json", &sealed)?;
    Ok(summary)
}

/// Parse trial lines (the summary always reads the text, so that a merge and
/// a single run compute from identical numbers).
pub fn parse_lines(lines: &[String], path: &std::path::Path) -> Result<Vec<TrialLine>, CampaignError> {
    parse_json_lines(lines, path)
}

/// Parse one JSON record per line (`path` and the 1-based line name a bad one).
pub fn parse_json_lines<T: serde::de::DeserializeOwned>(
    lines: &[String],
    path: &std::path::Path,
) -> Result<Vec<T>, CampaignError> {
    lines
        .iter()
        .enumerate()
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|e| CampaignError::TrialLine {
                path: path.to_path_buf(),
                line: i + 1,
                message: e.to_string(),
            })
        })
        .collect()
}
