//! The spectrum campaign's summary.json: the envelope's peak and the trial
//! that makes it, per-source peaks, the band fraction, medians over trials
//! and the study's shape check — a function of the trial lines (index
//! order) and the tracked envelopes alone, so a merge reproduces it.

use super::check::{DominantSources, StudyCheck, ASD_UNITS, BAND_HI_HZ, BAND_LO_HZ};
use super::envelope::{Tracked, TrackedEnvelopes};
use super::kind::SpectrumRecord;
use crate::campaign::{Manifest, Throughput};
use serde::Serialize;
use std::fmt::Write as _;

/// The summary written to summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Campaign name.
    pub campaign: String,
    /// Number of trials finished (ok or failed).
    pub trials: u64,
    /// Of which failed (their spectra are not in the envelope).
    pub failed: u64,
    /// Trials asked for (`--trials`); more than `trials` when interrupted.
    pub trials_requested: u64,
    /// Whether SIGINT/SIGTERM stopped the campaign: then `trials` are the
    /// ones that had finished — scattered indices, not trials 0..n, so
    /// `--trials n` does not reproduce this result.
    pub interrupted: bool,
    /// Campaign seed.
    pub seed: u64,
    /// Orbital periods per trial.
    pub periods: f64,
    /// Units of every ASD value below ([`ASD_UNITS`]).
    pub asd_units: String,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// The envelope's numbers (absent when no trial succeeded).
    #[serde(flatten)]
    pub spectrum: Option<SpectrumNumbers>,
    /// How fast the campaign ran (the only part that differs between runs).
    pub throughput: Throughput,
    /// `[i, n]` when these are the trials of one shard (`--shard i/n`),
    /// not the whole campaign: `campaign merge` combines the shards.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shard: Option<[u64; 2]>,
}

/// The envelope's numbers of summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct SpectrumNumbers {
    /// Mean orbital frequency over the successful trials, Hz.
    pub orbital_frequency_hz: f64,
    /// Frequency of the max-envelope peak, Hz.
    pub peak_frequency_hz: f64,
    /// The peak divided by the mean orbital frequency.
    pub peak_harmonic: f64,
    /// Height of the max-envelope peak, µN·m/√Hz.
    pub peak_asd_unm_per_rthz: f64,
    /// The trial whose spectrum makes the envelope's peak (its row in trials.csv).
    pub peak_trial: u64,
    /// Fraction of the envelope's spectral energy between 0.1 and 10 mHz.
    pub band_fraction_0p1_to_10_mhz: f64,
    /// Median over trials of each trial's own band fraction.
    pub band_fraction_trial_median: f64,
    /// Per-source envelope peaks, each with its frequency, height and trial.
    pub peak_by_source: SourcePeaks,
    /// Median over trials of the RMS total torque, µN·m.
    pub rms_total_median_unm: f64,
    /// The study's shape check: peak on f_orb or 2 f_orb (±5 %), ≥ 90 % in band.
    pub study_check: StudyCheck,
    /// The source with the largest envelope at each of the first harmonics.
    pub dominant_source_by_harmonic: DominantSources,
}

/// The peak of one source's envelope.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SourcePeak {
    /// Frequency of the peak, Hz.
    pub frequency_hz: f64,
    /// The peak over the mean orbital frequency.
    pub harmonic: f64,
    /// Height, µN·m/√Hz (study normalisation, [`ASD_UNITS`]).
    pub asd_study_unm_per_rthz: f64,
    /// The trial whose spectrum makes it.
    pub trial: u64,
}

/// The peak of each source's envelope.
#[derive(Debug, Clone, Serialize)]
pub struct SourcePeaks {
    /// Gravity gradient.
    pub gravity_gradient: SourcePeak,
    /// Drag.
    pub drag: SourcePeak,
    /// Solar pressure.
    pub solar: SourcePeak,
}

/// The peak of a tracked envelope and the trial that makes it.
fn peak_of(t: &Tracked, f_orb: f64) -> SourcePeak {
    let (frequency_hz, asd) = t.env.peak();
    let bin = (frequency_hz / t.env.df_hz).round() as usize - 1;
    SourcePeak { frequency_hz, harmonic: frequency_hz / f_orb, asd_study_unm_per_rthz: asd, trial: t.trial[bin] }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

impl Summary {
    /// Summarise the finished trials' lines (index order) and their envelopes.
    pub fn of(manifest: &Manifest, records: &[SpectrumRecord], env: &TrackedEnvelopes) -> Self {
        let ok: Vec<_> = records.iter().filter(|r| !r.failed()).filter_map(|r| r.metrics.as_ref()).collect();
        let sm = manifest.spectrum.expect("a spectrum campaign's manifest states its sampling");
        let spectrum = (!ok.is_empty()).then(|| {
            let f_orb = ok.iter().map(|m| m.orbital_frequency_hz).sum::<f64>() / ok.len() as f64;
            let total = peak_of(&env.total, f_orb);
            let spectra = env.spectra();
            SpectrumNumbers {
                orbital_frequency_hz: f_orb,
                peak_frequency_hz: total.frequency_hz,
                peak_harmonic: total.frequency_hz / f_orb,
                peak_asd_unm_per_rthz: total.asd_study_unm_per_rthz,
                peak_trial: total.trial,
                band_fraction_0p1_to_10_mhz: spectra.total.band_fraction(BAND_LO_HZ, BAND_HI_HZ),
                band_fraction_trial_median: median(ok.iter().map(|m| m.band_fraction_0p1_to_10_mhz).collect()),
                peak_by_source: SourcePeaks {
                    gravity_gradient: peak_of(&env.gravity_gradient, f_orb),
                    drag: peak_of(&env.drag, f_orb),
                    solar: peak_of(&env.solar, f_orb),
                },
                rms_total_median_unm: median(ok.iter().map(|m| m.rms_total_unm).collect()),
                study_check: StudyCheck::of(&spectra.total, f_orb),
                dominant_source_by_harmonic: DominantSources::of(&spectra, f_orb),
            }
        });
        Self {
            campaign: manifest.campaign.clone(),
            trials: records.len() as u64,
            failed: records.iter().filter(|r| r.failed()).count() as u64,
            trials_requested: manifest
                .shard
                .map_or(manifest.trials, |[i, n]| (0..manifest.trials).filter(|k| k % n == i).count() as u64),
            interrupted: manifest.interrupted_after.is_some(),
            seed: sm.seed,
            periods: sm.periods,
            asd_units: ASD_UNITS.to_string(),
            sample_rate_hz: sm.sample_rate_hz,
            spectrum,
            throughput: manifest.work.throughput(),
            shard: manifest.shard,
        }
    }
}

impl Summary {
    /// The human summary, every number with its unit.
    pub fn text(&self) -> String {
        let mut t = String::new();
        let w = &mut t;
        let _ = writeln!(
            w,
            "disturbance spectrum{}: {} trials, seed {}, {} orbital periods each, sampled at {} Hz",
            self.shard.map_or(String::new(), |[i, n]| format!(" (shard {i}/{n}, not the whole campaign)")),
            if self.interrupted {
                format!("{} of {} (interrupted)", self.trials, self.trials_requested)
            } else {
                self.trials.to_string()
            },
            self.seed,
            self.periods,
            self.sample_rate_hz
        );
        let _ = writeln!(w, "  ASD units                {}", self.asd_units);
        if self.failed > 0 {
            let _ = writeln!(w, "  failed trials            {} (see trials.jsonl; not in the envelope)", self.failed);
        }
        let Some(n) = &self.spectrum else {
            let _ = writeln!(w, "  no trial succeeded: no spectrum");
            return t;
        };
        let _ = writeln!(
            w,
            "  mean orbital frequency   {:.4e} Hz (period {:.1} min)",
            n.orbital_frequency_hz,
            1.0 / n.orbital_frequency_hz / 60.0
        );
        let _ = writeln!(
            w,
            "  envelope peak            {:.4e} Hz ({:.2} × f_orb), {:.3} µN·m/√Hz, from trial {}",
            n.peak_frequency_hz, n.peak_harmonic, n.peak_asd_unm_per_rthz, n.peak_trial
        );
        let p = &n.peak_by_source;
        for (name, s) in [("gravity gradient", &p.gravity_gradient), ("drag", &p.drag), ("solar pressure", &p.solar)] {
            let _ = writeln!(
                w,
                "  peak, {name:<18} {:.4e} Hz ({:.2} × f_orb), {:.3} µN·m/√Hz, from trial {}",
                s.frequency_hz, s.harmonic, s.asd_study_unm_per_rthz, s.trial
            );
        }
        let _ = writeln!(
            w,
            "  energy in 0.1–10 mHz     {:.1} % (envelope), {:.1} % (median trial)",
            100.0 * n.band_fraction_0p1_to_10_mhz,
            100.0 * n.band_fraction_trial_median
        );
        let _ = writeln!(w, "  median RMS torque        {:.4} µN·m (mean removed)", n.rms_total_median_unm);
        let c = &n.study_check;
        let _ = writeln!(
            w,
            "  study check              {}: peak {:.3} × f_orb ({} f_orb ± {:.0} %: {}), band fraction {:.4} (≥ {})",
            if c.passed { "pass" } else { "FAIL" },
            c.peak_to_orbital_ratio,
            c.nearest_harmonic,
            100.0 * super::HARMONIC_TOLERANCE,
            if c.peak_on_f_orb_or_2f_orb { "yes" } else { "no" },
            c.band_fraction_0p1_to_10_mhz,
            c.band_fraction_min
        );
        for h in &n.dominant_source_by_harmonic.harmonics {
            let a = &h.asd_study_unm_per_rthz;
            let _ = writeln!(
                w,
                "  {} f_orb dominant         {:<16} (gravity gradient {:.3}, drag {:.3}, solar {:.3} µN·m/√Hz)",
                h.harmonic,
                h.dominant.label(),
                a.gravity_gradient,
                a.drag,
                a.solar
            );
        }
        t
    }
}
