//! summary.json and summary.csv: per level, statistics of the trials' RMS
//! pointing, a deterministic function of the trial lines sorted by index (so
//! a merge of shards reproduces the unsharded numbers exactly).

use super::plan::LevelInfo;
pub use super::stats::Stats;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One level of summary.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LevelSummary {
    /// Telescope per-axis 1σ, arcsec.
    pub sensing_per_axis_arcsec: Option<f64>,
    /// √2 × per-axis (the two line-of-sight axes): how the study quotes sensing error.
    pub sensing_total_arcsec: Option<f64>,
    /// Trials of the level.
    pub n: u64,
    /// Of which failed (a run failure, a lost guide star or a requirement).
    pub failed: u64,
    /// Of the failed, those that failed only a `[requirements]` limit
    /// (their run was sound: their metrics count in the statistics below).
    pub failed_requirements: u64,
    /// Passed / n (null without trials).
    pub pass_fraction: Option<f64>,
    /// Wilson score 95 % interval of the pass fraction, [low, high].
    pub pass_wilson95: Option<[f64; 2]>,
    /// RMS line-of-sight error over the measured window, arcsec, of the
    /// trials whose run was sound (passed, or failed only a requirement).
    pub rms_los_arcsec: Stats,
    /// Each such trial's RMS LOS over the level's total sensing error
    /// (`sensing_total_arcsec`): the study's "pointing tracks sensing" ratio.
    pub pointing_to_sensing: Stats,
    /// RMS line-of-sight error over the whole run (warmup included), arcsec.
    pub rms_los_whole_arcsec: Stats,
    /// The level's place on the sweep (absent without a sweep).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepPoint>,
}

/// Where a level sits on the campaign's sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The first sweep axis's dotted scenario key (summary.svg's x axis
    /// when the sweep leaves the sensing error unchanged).
    pub key: String,
    /// Its value at this level.
    pub value: f64,
    /// Every key the level's sweep set and its value (all axes and their
    /// linked keys).
    pub set: BTreeMap<String, f64>,
}

impl SweepPoint {
    /// The point of a level, if the campaign sweeps.
    pub fn of(info: &LevelInfo) -> Option<Self> {
        let (key, value) = info.values.first()?;
        let set = info.set_values().map(|(k, v)| (k.to_string(), v)).collect();
        Some(Self { key: key.clone(), value: *value, set })
    }
}

/// How fast the campaign ran (the only part that differs between runs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Throughput {
    /// Trials per wall-clock second.
    pub trials_per_s: f64,
    /// Simulated ticks (warmup included) per wall-clock second, all jobs together.
    pub ticks_per_s: f64,
    /// Trials run at once.
    pub jobs: usize,
}

/// summary.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignSummary {
    /// Campaign name.
    pub campaign: String,
    /// Trials summarised.
    pub trials: u64,
    /// Of which failed.
    pub failed: u64,
    /// Per level.
    pub levels: Vec<LevelSummary>,
    /// Throughput.
    pub throughput: Throughput,
    /// Set when SIGINT/SIGTERM stopped the campaign: the trials that had
    /// finished (the ones summarised), as campaign.json states it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interrupted_after: Option<u64>,
    /// `[i, n]` when these are the trials of one shard (`--shard i/n`),
    /// not the whole campaign: `campaign merge` combines the shards.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<[u64; 2]>,
}

impl CampaignSummary {
    /// The campaign's name, with "shard i/n" when these are one shard's trials.
    pub fn label(&self) -> String {
        match self.shard {
            Some([i, n]) => format!("{} (shard {i}/{n}, not the whole campaign)", self.campaign),
            None => self.campaign.clone(),
        }
    }
}

/// The few fields of a trial line the summary reads (everything else in
/// the line is passed through verbatim).
#[derive(Debug, Clone, Deserialize)]
pub struct TrialLine {
    /// Global trial index.
    pub index: u64,
    /// Level index.
    pub level: usize,
    /// "ok" or "failed".
    pub status: String,
    /// Metrics, if it ran.
    pub metrics: Option<LineMetrics>,
    /// Its requirement checks (present only when its run was sound).
    #[serde(default)]
    pub requirements: Vec<LineCheck>,
}

/// The part of a requirement check the summary reads.
#[derive(Debug, Clone, Deserialize)]
pub struct LineCheck {
    /// Whether the trial met it.
    pub passed: bool,
}

impl TrialLine {
    /// Whether the trial's run was sound: it passed, or failed only a requirement.
    pub fn sound(&self) -> bool {
        self.status == "ok" || self.requirement_failure()
    }

    /// Whether it failed on a requirement (and on nothing else).
    pub fn requirement_failure(&self) -> bool {
        self.status != "ok" && self.requirements.iter().any(|c| !c.passed)
    }
}

/// The metrics the summary reads.
#[derive(Debug, Clone, Deserialize)]
pub struct LineMetrics {
    /// Measured-window RMS LOS, arcsec.
    pub rms_los_arcsec: f64,
    /// Whole-run RMS LOS, arcsec.
    pub rms_los_whole_arcsec: f64,
}

/// One row of summary.csv.
#[derive(Debug, Clone, Serialize)]
pub struct CsvRow {
    /// Level index.
    pub level: usize,
    /// Per-axis sensing, arcsec.
    pub sensing_per_axis_arcsec: Option<f64>,
    /// Total sensing, arcsec.
    pub sensing_total_arcsec: Option<f64>,
    /// Trials.
    pub n: u64,
    /// Failed trials.
    pub failed: u64,
    /// Of which failed only a requirement.
    pub failed_requirements: u64,
    /// Passed / n.
    pub pass_fraction: Option<f64>,
    /// Wilson 95 % interval of the pass fraction, low end.
    pub pass_wilson95_low: Option<f64>,
    /// Its high end.
    pub pass_wilson95_high: Option<f64>,
    /// Mean RMS LOS over total sensing.
    pub pointing_to_sensing_mean: Option<f64>,
    /// Smallest.
    pub pointing_to_sensing_min: Option<f64>,
    /// Largest.
    pub pointing_to_sensing_max: Option<f64>,
    /// Mean RMS LOS (measured), arcsec.
    pub rms_los_mean_arcsec: Option<f64>,
    /// Its standard deviation.
    pub rms_los_std_arcsec: Option<f64>,
    /// Smallest.
    pub rms_los_min_arcsec: Option<f64>,
    /// Largest.
    pub rms_los_max_arcsec: Option<f64>,
    /// Mean whole-run RMS LOS, arcsec.
    pub rms_los_whole_mean_arcsec: Option<f64>,
    /// Its standard deviation.
    pub rms_los_whole_std_arcsec: Option<f64>,
    /// The first sweep axis's key (empty without a sweep).
    pub sweep_key: Option<String>,
    /// Its value at this level.
    pub sweep_value: Option<f64>,
}

/// Summarise trial lines sorted by index over `levels`.
pub fn summarise(campaign: &str, levels: &[LevelInfo], trials: &[TrialLine], throughput: Throughput) -> CampaignSummary {
    let levels = levels
        .iter()
        .enumerate()
        .map(|(li, info)| {
            let of_level: Vec<&TrialLine> = trials.iter().filter(|t| t.level == li).collect();
            let ok: Vec<&LineMetrics> = of_level.iter().filter(|t| t.sound()).filter_map(|t| t.metrics.as_ref()).collect();
            let pick = |f: fn(&LineMetrics) -> f64| ok.iter().map(|m| f(m)).collect::<Vec<f64>>();
            let sensing_total = info.sensing_per_axis_arcsec.map(|s| s * std::f64::consts::SQRT_2);
            let (n, failed) = (of_level.len() as u64, of_level.iter().filter(|t| t.status != "ok").count() as u64);
            let ratios: Vec<f64> = match sensing_total {
                Some(s) if s > 0.0 => pick(|m| m.rms_los_arcsec).iter().map(|r| r / s).collect(),
                _ => vec![],
            };
            LevelSummary {
                sensing_per_axis_arcsec: info.sensing_per_axis_arcsec,
                sensing_total_arcsec: sensing_total,
                n,
                failed,
                failed_requirements: of_level.iter().filter(|t| t.requirement_failure()).count() as u64,
                pass_fraction: (n > 0).then(|| (n - failed) as f64 / n as f64),
                pass_wilson95: super::verdict::wilson_interval(n - failed, n, super::verdict::Z_95),
                rms_los_arcsec: Stats::of(&pick(|m| m.rms_los_arcsec)),
                pointing_to_sensing: Stats::of(&ratios),
                rms_los_whole_arcsec: Stats::of(&pick(|m| m.rms_los_whole_arcsec)),
                sweep: SweepPoint::of(info),
            }
        })
        .collect::<Vec<_>>();
    CampaignSummary {
        campaign: campaign.to_string(),
        trials: trials.len() as u64,
        failed: trials.iter().filter(|t| t.status != "ok").count() as u64,
        levels,
        throughput,
        interrupted_after: None,
        shard: None,
    }
}

impl CampaignSummary {
    /// The rows of summary.csv.
    pub fn csv_rows(&self) -> Vec<CsvRow> {
        self.levels
            .iter()
            .enumerate()
            .map(|(i, l)| CsvRow {
                level: i,
                sensing_per_axis_arcsec: l.sensing_per_axis_arcsec,
                sensing_total_arcsec: l.sensing_total_arcsec,
                n: l.n,
                failed: l.failed,
                failed_requirements: l.failed_requirements,
                pass_fraction: l.pass_fraction,
                pass_wilson95_low: l.pass_wilson95.map(|w| w[0]),
                pass_wilson95_high: l.pass_wilson95.map(|w| w[1]),
                pointing_to_sensing_mean: l.pointing_to_sensing.mean,
                pointing_to_sensing_min: l.pointing_to_sensing.min,
                pointing_to_sensing_max: l.pointing_to_sensing.max,
                rms_los_mean_arcsec: l.rms_los_arcsec.mean,
                rms_los_std_arcsec: l.rms_los_arcsec.std,
                rms_los_min_arcsec: l.rms_los_arcsec.min,
                rms_los_max_arcsec: l.rms_los_arcsec.max,
                rms_los_whole_mean_arcsec: l.rms_los_whole_arcsec.mean,
                rms_los_whole_std_arcsec: l.rms_los_whole_arcsec.std,
                sweep_key: l.sweep.as_ref().map(|p| p.key.clone()),
                sweep_value: l.sweep.as_ref().map(|p| p.value),
            })
            .collect()
    }
}
