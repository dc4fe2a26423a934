//! summary.json and summary.csv: per level, statistics of the trials' RMS
//! pointing, a deterministic function of the trial lines sorted by index (so
//! a merge of shards reproduces the unsharded numbers exactly).

use super::plan::LevelInfo;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Statistics over a level's successful trials (null when there are none).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Stats {
    /// Mean.
    pub mean: Option<f64>,
    /// Sample standard deviation (n − 1; 0 for one trial).
    pub std: Option<f64>,
    /// mean − 3σ.
    pub lower: Option<f64>,
    /// mean + 3σ.
    pub upper: Option<f64>,
    /// Smallest.
    pub min: Option<f64>,
    /// Largest.
    pub max: Option<f64>,
}

impl Stats {
    /// Statistics of `v`, summed in the order given.
    pub fn of(v: &[f64]) -> Self {
        if v.is_empty() {
            return Self::default();
        }
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let std = if v.len() > 1 { (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt() } else { 0.0 };
        Self {
            mean: Some(mean),
            std: Some(std),
            lower: Some(mean - 3.0 * std),
            upper: Some(mean + 3.0 * std),
            min: v.iter().copied().reduce(f64::min),
            max: v.iter().copied().reduce(f64::max),
        }
    }
}

/// One level of summary.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LevelSummary {
    /// Telescope per-axis 1σ, arcsec.
    pub sensing_per_axis_arcsec: Option<f64>,
    /// √2 × per-axis (the two line-of-sight axes): how the study quotes sensing error.
    pub sensing_total_arcsec: Option<f64>,
    /// Trials of the level.
    pub n: u64,
    /// Of which failed.
    pub failed: u64,
    /// RMS line-of-sight error over the measured window, arcsec.
    pub rms_los_arcsec: Stats,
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
            let ok: Vec<&LineMetrics> = of_level.iter().filter(|t| t.status == "ok").filter_map(|t| t.metrics.as_ref()).collect();
            let pick = |f: fn(&LineMetrics) -> f64| ok.iter().map(|m| f(m)).collect::<Vec<f64>>();
            LevelSummary {
                sensing_per_axis_arcsec: info.sensing_per_axis_arcsec,
                sensing_total_arcsec: info.sensing_per_axis_arcsec.map(|s| s * std::f64::consts::SQRT_2),
                n: of_level.len() as u64,
                failed: of_level.iter().filter(|t| t.status != "ok").count() as u64,
                rms_los_arcsec: Stats::of(&pick(|m| m.rms_los_arcsec)),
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

#[cfg(test)]
mod tests {
    use super::Stats;

    #[test]
    fn stats_match_hand_values() {
        // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sample variance 32/7.
        let s = Stats::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        let sd = (32.0f64 / 7.0).sqrt();
        assert_eq!(s.mean, Some(5.0));
        assert!((s.std.unwrap() - sd).abs() < 1e-12);
        assert!((s.upper.unwrap() - (5.0 + 3.0 * sd)).abs() < 1e-12);
        assert!((s.lower.unwrap() - (5.0 - 3.0 * sd)).abs() < 1e-12);
        assert_eq!((s.min, s.max), (Some(2.0), Some(9.0)));
        assert_eq!(Stats::of(&[]).mean, None);
        assert_eq!(Stats::of(&[3.0]).std, Some(0.0));
    }
}
