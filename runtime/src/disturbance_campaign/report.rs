//! The spectrum campaign's files: spectrum.csv, trials.csv, spectrum.svg,
//! summary.json, envelope.bin, trials.jsonl and campaign.json — written
//! alike by a run and by a merge of shards, from the trial lines (parsed
//! back from their text, so both compute from identical numbers) and the
//! tracked envelopes. Every ASD is in µN·m/√Hz in the study's normalisation
//! ([`super::ASD_UNITS`]), which spectrum.csv says in a leading `#` comment line.

use super::envelope::TrackedEnvelopes;
use super::kind::SpectrumRecord;
use super::summary::Summary;
use crate::campaign::{write_trials, CampaignError, Manifest};
use crate::output::{OutputDir, OutputError};
use crate::plot::{decimate_log_max, LogLogChart, RefLine, Series, PALETTE};
use serde::Serialize;
use std::path::PathBuf;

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

fn trial_row(r: &SpectrumRecord) -> Option<TrialRow> {
    let m = r.metrics.as_ref().filter(|_| !r.failed())?;
    Some(TrialRow {
        trial: r.index,
        semi_major_axis_altitude_km: m.semi_major_axis_altitude_km,
        perigee_altitude_km: m.perigee_altitude_km,
        eccentricity: m.eccentricity,
        inclination_deg: m.inclination_deg,
        epoch_jd: m.epoch_jd,
        orbital_frequency_hz: m.orbital_frequency_hz,
        samples: m.samples,
        peak_frequency_hz: m.peak_frequency_hz,
        peak_asd_unm_per_rthz: m.peak_asd_unm_per_rthz,
        rms_total_unm: m.rms_total_unm,
        rms_gravity_gradient_unm: m.rms_gravity_gradient_unm,
        rms_drag_unm: m.rms_drag_unm,
        rms_solar_unm: m.rms_solar_unm,
        shadow_fraction: m.shadow_fraction,
    })
}

/// Parse a spectrum campaign's trial lines (`path` names them in errors).
pub fn parse_records(lines: &[String], path: &std::path::Path) -> Result<Vec<SpectrumRecord>, CampaignError> {
    crate::campaign::parse_json_lines(lines, path)
}

/// Write every output of `lines` (sorted by index) and `env` into `out`;
/// returns the summary and the files written. spectrum.csv and
/// spectrum.svg need a trial that succeeded.
pub fn write_outputs(
    out: &OutputDir,
    manifest: &Manifest,
    lines: &[String],
    env: &TrackedEnvelopes,
) -> Result<(Summary, Vec<PathBuf>), CampaignError> {
    let records = parse_records(lines, &out.path("trials.jsonl"))?;
    let summary = Summary::of(manifest, &records, env);
    let sealed = write_trials(out, manifest, lines)?;
    let mut written = vec![out.path("trials.jsonl")];
    let rows: Vec<TrialRow> = records.iter().filter_map(trial_row).collect();
    written.push(out.write_csv("trials.csv", &rows)?);
    written.push(out.write_bytes("envelope.bin", &env.to_bytes())?);
    if let Some(numbers) = &summary.spectrum {
        written.push(write_spectrum_csv(out, env)?);
        written.push(plot(out, env, summary.trials - summary.failed, numbers.orbital_frequency_hz, summary.shard)?);
    }
    written.push(out.write_json("summary.json", &summary)?);
    written.push(out.write_json("campaign.json", &sealed)?);
    Ok((summary, written))
}

/// Write spectrum.csv of the envelopes.
pub fn write_spectrum_csv(out: &OutputDir, env: &TrackedEnvelopes) -> Result<PathBuf, OutputError> {
    let rows: Vec<SpectrumRow> = (0..env.total.env.asd.len())
        .map(|i| SpectrumRow {
            frequency_hz: env.total.env.frequency_hz(i),
            asd_study_total_unm_per_rthz: env.total.env.asd[i],
            asd_study_gravity_gradient_unm_per_rthz: env.gravity_gradient.env.asd[i],
            asd_study_drag_unm_per_rthz: env.drag.env.asd[i],
            asd_study_solar_unm_per_rthz: env.solar.env.asd[i],
        })
        .collect();
    out.write_bytes("spectrum.csv", &spectrum_csv(&rows, out)?)
}

fn plot(
    out: &OutputDir,
    env: &TrackedEnvelopes,
    trials: u64,
    f_orb: f64,
    shard: Option<[u64; 2]>,
) -> Result<PathBuf, OutputError> {
    let curve = |name: &str, s: &crate::spectrum::Spectrum, color, dashed| Series {
        name: name.to_string(),
        points: decimate_log_max(&(0..s.asd.len()).map(|i| (s.frequency_hz(i), s.asd[i])).collect::<Vec<_>>(), 1500),
        color,
        dashed,
    };
    let chart = LogLogChart {
        title: format!(
            "Disturbance torque ASD, max over {trials} trials{}",
            shard.map_or(String::new(), |[i, n]| format!(" (shard {i}/{n}, not the whole campaign)"))
        ),
        x_label: "frequency [Hz]".into(),
        y_label: "ASD [µN·m/√Hz], study normalisation (√2 × one-sided)".into(),
        series: vec![
            curve("total", &env.total.env, PALETTE[0], false),
            curve("gravity gradient", &env.gravity_gradient.env, PALETTE[1], true),
            curve("drag", &env.drag.env, PALETTE[2], true),
            curve("solar pressure", &env.solar.env, PALETTE[3], true),
        ],
        vlines: (1..=6).map(|h| RefLine { at: h as f64 * f_orb, label: format!("{h}f") }).collect(),
        hlines: vec![],
    };
    chart.write(out, "spectrum.svg")
}
