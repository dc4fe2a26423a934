//! The campaign's outputs: spectrum.csv, trials.csv, spectrum.svg and
//! summary.json. Every ASD is in µN·m/√Hz in the study's normalisation
//! ([`ASD_UNITS`]), which spectrum.csv says in a leading `#` comment line.

use super::check::{DominantSources, StudyCheck, ASD_UNITS, BAND_HI_HZ, BAND_LO_HZ};
use super::{CampaignOptions, CampaignResult, Envelopes, TrialResult};
use crate::output::{OutputDir, OutputError};
use crate::plot::{decimate_log_max, LogLogChart, RefLine, Series, PALETTE};
use crate::spectrum::Spectrum;
use finepoint_plant::constants::R_EARTH_M;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// The summary written to summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Number of trials combined.
    pub trials: u64,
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
    /// Mean orbital frequency over trials, Hz.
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

/// The peak of `env` (the max over trials of `pick`) and the trial that makes it.
fn peak_of(env: &Spectrum, trials: &[TrialResult], pick: impl Fn(&TrialResult) -> &Spectrum, f_orb: f64) -> SourcePeak {
    let (frequency_hz, asd) = env.peak();
    let bin = (frequency_hz / env.df_hz).round() as usize - 1;
    // The envelope resamples each trial onto its grid: the same resampling
    // finds the trial whose value is the envelope's at the peak bin.
    let trial = trials
        .iter()
        .map(|t| (t.setup.index, pick(t).resample(env.df_hz, env.asd.len()).asd[bin]))
        .fold((0, f64::NEG_INFINITY), |best, (i, v)| if v > best.1 { (i, v) } else { best })
        .0;
    SourcePeak { frequency_hz, harmonic: frequency_hz / f_orb, asd_study_unm_per_rthz: asd, trial }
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
    /// Summarise trials and envelopes.
    pub fn from_results(opts: &CampaignOptions, trials: &[TrialResult], env: &Envelopes) -> Self {
        let f_orb = trials.iter().map(|t| t.orbital_frequency_hz).sum::<f64>() / trials.len() as f64;
        let total = peak_of(&env.total, trials, |t| &t.spectra.total, f_orb);
        let (f_peak, a_peak) = (total.frequency_hz, total.asd_study_unm_per_rthz);
        Self {
            trials: opts.trials,
            trials_requested: opts.trials,
            interrupted: false,
            seed: opts.seed,
            periods: opts.periods,
            asd_units: ASD_UNITS.to_string(),
            sample_rate_hz: opts.sample_rate_hz,
            orbital_frequency_hz: f_orb,
            peak_frequency_hz: f_peak,
            peak_harmonic: f_peak / f_orb,
            peak_asd_unm_per_rthz: a_peak,
            peak_trial: total.trial,
            band_fraction_0p1_to_10_mhz: env.total.band_fraction(BAND_LO_HZ, BAND_HI_HZ),
            band_fraction_trial_median: median(
                trials.iter().map(|t| t.spectra.total.band_fraction(BAND_LO_HZ, BAND_HI_HZ)).collect(),
            ),
            peak_by_source: SourcePeaks {
                gravity_gradient: peak_of(&env.gravity_gradient, trials, |t| &t.spectra.gravity_gradient, f_orb),
                drag: peak_of(&env.drag, trials, |t| &t.spectra.drag, f_orb),
                solar: peak_of(&env.solar, trials, |t| &t.spectra.solar, f_orb),
            },
            rms_total_median_unm: median(trials.iter().map(|t| t.rms_total_nm * 1e6).collect()),
            study_check: StudyCheck::of(&env.total, f_orb),
            dominant_source_by_harmonic: DominantSources::of(env, f_orb),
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
            "disturbance spectrum: {} trials, seed {}, {} orbital periods each, sampled at {} Hz",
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
        let _ = writeln!(
            w,
            "  mean orbital frequency   {:.4e} Hz (period {:.1} min)",
            self.orbital_frequency_hz,
            1.0 / self.orbital_frequency_hz / 60.0
        );
        let _ = writeln!(
            w,
            "  envelope peak            {:.4e} Hz ({:.2} × f_orb), {:.3} µN·m/√Hz, from trial {}",
            self.peak_frequency_hz, self.peak_harmonic, self.peak_asd_unm_per_rthz, self.peak_trial
        );
        let p = &self.peak_by_source;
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
            100.0 * self.band_fraction_0p1_to_10_mhz,
            100.0 * self.band_fraction_trial_median
        );
        let _ = writeln!(w, "  median RMS torque        {:.4} µN·m (mean removed)", self.rms_total_median_unm);
        let c = &self.study_check;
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
        for h in &self.dominant_source_by_harmonic.harmonics {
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

/// One row of spectrum.csv. The `asd_study_*` columns are in the study's
/// normalisation A_k = 2|X_k|/√(F_s N), √2 above the conventional one-sided
/// ASD, in µN·m/√Hz.
#[derive(Debug, Clone, Serialize)]
pub struct SpectrumRow {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Max over trials of the total torque ASD, µN·m/√Hz (study normalisation).
    pub asd_study_total_unm_per_rthz: f64,
    /// Same, gravity gradient only.
    pub asd_study_gravity_gradient_unm_per_rthz: f64,
    /// Same, drag only.
    pub asd_study_drag_unm_per_rthz: f64,
    /// Same, solar pressure only.
    pub asd_study_solar_unm_per_rthz: f64,
}

/// The comment line that opens spectrum.csv.
pub const SPECTRUM_CSV_COMMENT: &str = "# asd_study_* columns: max over trials per bin, µN·m/√Hz, in the study's \
                                        normalisation A_k = 2|X_k|/sqrt(F_s N), sqrt(2) above the conventional \
                                        one-sided ASD\n";

fn spectrum_csv(rows: &[SpectrumRow], out: &OutputDir) -> Result<Vec<u8>, OutputError> {
    let csv_err = |source| OutputError::Csv { path: out.path("spectrum.csv"), source };
    let mut w = csv::Writer::from_writer(SPECTRUM_CSV_COMMENT.as_bytes().to_vec());
    for r in rows {
        w.serialize(r).map_err(csv_err)?;
    }
    w.into_inner().map_err(|e| csv_err(e.into_error().into()))
}

/// One row of trials.csv.
#[derive(Debug, Clone, Serialize)]
pub struct TrialRow {
    /// Trial index (its generator is stream `trial` of the campaign seed).
    pub trial: u64,
    /// Semi-major axis minus the Earth's radius, km.
    pub semi_major_axis_altitude_km: f64,
    /// Perigee altitude a(1 − e) minus the Earth's radius, km.
    pub perigee_altitude_km: f64,
    /// Eccentricity.
    pub eccentricity: f64,
    /// Inclination, degrees.
    pub inclination_deg: f64,
    /// Start epoch, Julian date UTC.
    pub epoch_jd: f64,
    /// Orbital frequency, Hz.
    pub orbital_frequency_hz: f64,
    /// Samples.
    pub samples: usize,
    /// Frequency of this trial's peak, Hz.
    pub peak_frequency_hz: f64,
    /// Height of this trial's peak, µN·m/√Hz.
    pub peak_asd_unm_per_rthz: f64,
    /// RMS torque (mean removed), µN·m: total, gravity gradient, drag, solar.
    pub rms_total_unm: f64,
    /// Gravity-gradient RMS, µN·m.
    pub rms_gravity_gradient_unm: f64,
    /// Drag RMS, µN·m.
    pub rms_drag_unm: f64,
    /// Solar RMS, µN·m.
    pub rms_solar_unm: f64,
    /// Fraction of samples in shadow.
    pub shadow_fraction: f64,
}

fn trial_row(t: &TrialResult) -> TrialRow {
    let (f, a) = t.spectra.total.peak();
    TrialRow {
        trial: t.setup.index,
        semi_major_axis_altitude_km: (t.setup.elements.semi_major_axis_m - R_EARTH_M) / 1e3,
        perigee_altitude_km: (t.setup.elements.semi_major_axis_m * (1.0 - t.setup.elements.eccentricity) - R_EARTH_M) / 1e3,
        eccentricity: t.setup.elements.eccentricity,
        inclination_deg: t.setup.elements.inclination_rad.to_degrees(),
        epoch_jd: t.setup.epoch.jd_utc(),
        orbital_frequency_hz: t.orbital_frequency_hz,
        samples: t.samples,
        peak_frequency_hz: f,
        peak_asd_unm_per_rthz: a,
        rms_total_unm: t.rms_total_nm * 1e6,
        rms_gravity_gradient_unm: t.rms_by_source_nm[0] * 1e6,
        rms_drag_unm: t.rms_by_source_nm[1] * 1e6,
        rms_solar_unm: t.rms_by_source_nm[2] * 1e6,
        shadow_fraction: t.shadow_fraction,
    }
}

/// Write spectrum.csv, trials.csv, spectrum.svg and summary.json into `out`.
pub fn write_outputs(result: &CampaignResult, out: &OutputDir) -> Result<Vec<PathBuf>, OutputError> {
    let env = &result.envelopes;
    let rows: Vec<SpectrumRow> = (0..env.total.asd.len())
        .map(|i| SpectrumRow {
            frequency_hz: env.total.frequency_hz(i),
            asd_study_total_unm_per_rthz: env.total.asd[i],
            asd_study_gravity_gradient_unm_per_rthz: env.gravity_gradient.asd[i],
            asd_study_drag_unm_per_rthz: env.drag.asd[i],
            asd_study_solar_unm_per_rthz: env.solar.asd[i],
        })
        .collect();
    let mut written = vec![out.write_bytes("spectrum.csv", &spectrum_csv(&rows, out)?)?];
    let trials: Vec<TrialRow> = result.trials.iter().map(trial_row).collect();
    written.push(out.write_csv("trials.csv", &trials)?);
    let f_orb = result.summary.orbital_frequency_hz;
    let curve = |name: &str, s: &crate::spectrum::Spectrum, color, dashed| Series {
        name: name.to_string(),
        points: decimate_log_max(&(0..s.asd.len()).map(|i| (s.frequency_hz(i), s.asd[i])).collect::<Vec<_>>(), 1500),
        color,
        dashed,
    };
    let chart = LogLogChart {
        title: format!("Disturbance torque ASD, max over {} trials", result.summary.trials),
        x_label: "frequency [Hz]".into(),
        y_label: "ASD [µN·m/√Hz], study normalisation (√2 × one-sided)".into(),
        series: vec![
            curve("total", &env.total, PALETTE[0], false),
            curve("gravity gradient", &env.gravity_gradient, PALETTE[1], true),
            curve("drag", &env.drag, PALETTE[2], true),
            curve("solar pressure", &env.solar, PALETTE[3], true),
        ],
        vlines: (1..=6).map(|h| RefLine { at: h as f64 * f_orb, label: format!("{h}f") }).collect(),
        hlines: vec![],
    };
    written.push(chart.write(out, "spectrum.svg")?);
    written.push(out.write_json("summary.json", &result.summary)?);
    Ok(written)
}
