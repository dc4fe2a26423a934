//! The spectrum kind of a campaign (`kind = "spectrum"`): trial `i` is drawn
//! by the campaign's own [`draw_trial`] (seed, orbit, epoch, inertia, CG —
//! the code closed-loop trials are drawn with), validated like any trial
//! scenario, then integrated at inertially fixed attitude for its spectra.
//! Its line of trials.jsonl holds what it ran with and its peak numbers.

use super::check::{BAND_HI_HZ, BAND_LO_HZ};
use super::envelope::TrackedEnvelopes;
use super::trial::{run_trial_until, samples, TrialResult, TrialSetup};
use crate::campaign::{draw_trial, draw_world, Dispersed, Kind, Manifest, Plan, SpectrumManifest};
use finepoint_plant::constants::R_EARTH_M;
use serde::{Deserialize, Serialize};
use std::sync::atomic::AtomicBool;

/// A trial's peak numbers (µN·m/√Hz in the study's normalisation; µN·m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpectrumMetrics {
    /// Torque samples N.
    pub samples: usize,
    /// Orbital frequency 1/T, Hz.
    pub orbital_frequency_hz: f64,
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
    /// Frequency of this trial's total-torque peak, Hz.
    pub peak_frequency_hz: f64,
    /// Height of that peak, µN·m/√Hz.
    pub peak_asd_unm_per_rthz: f64,
    /// Fraction of this trial's Σ A_k² in 0.1–10 mHz.
    pub band_fraction_0p1_to_10_mhz: f64,
    /// RMS total torque (mean removed), µN·m.
    pub rms_total_unm: f64,
    /// Gravity-gradient RMS, µN·m.
    pub rms_gravity_gradient_unm: f64,
    /// Drag RMS, µN·m.
    pub rms_drag_unm: f64,
    /// Solar RMS, µN·m.
    pub rms_solar_unm: f64,
    /// Fraction of samples in full or partial shadow.
    pub shadow_fraction: f64,
}

/// One line of a spectrum campaign's trials.jsonl.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpectrumRecord {
    /// Global trial index.
    pub index: u64,
    /// Level index (a spectrum campaign has one level).
    pub level: usize,
    /// The trial's seed (it draws the inertially fixed attitude).
    pub seed: u64,
    /// What the trial ran with.
    pub dispersed: Option<Dispersed>,
    /// Its peak numbers (null if it did not run).
    pub metrics: Option<SpectrumMetrics>,
    /// "ok" or "failed".
    pub status: String,
    /// Why it failed (null if ok).
    pub reason: Option<String>,
}

impl SpectrumRecord {
    /// Whether the trial failed.
    pub fn failed(&self) -> bool {
        self.status != "ok"
    }
}

/// A spectrum campaign ready to run: its plan, sampling and grid.
#[derive(Debug, Clone)]
pub struct SpectrumPlan<'a> {
    /// The campaign.
    pub plan: &'a Plan,
    /// Seed and sampling, as the manifest states them.
    pub manifest: SpectrumManifest,
    /// The envelope grid's bin spacing, Hz.
    pub df_hz: f64,
    /// The envelope grid's bin count.
    pub bins: usize,
}

/// What one spectrum trial produced.
#[derive(Debug, Clone)]
pub struct SpectrumTrial {
    /// Its line.
    pub record: SpectrumRecord,
    /// Its spectra and setup (None if it failed before running, or was stopped).
    pub result: Option<TrialResult>,
    /// Whether SIGINT/SIGTERM stopped it.
    pub interrupted: bool,
}

impl<'a> SpectrumPlan<'a> {
    /// The spectrum view of `plan`; the grid is the finest of any of the
    /// campaign's trials (their drawn orbits' records), so that every shard
    /// resamples onto the same one.
    pub fn new(plan: &'a Plan) -> Self {
        let s = plan.file.spectrum.clone().unwrap_or_default();
        let manifest = SpectrumManifest { seed: plan.file.seed, periods: s.periods, sample_rate_hz: s.sample_rate_hz };
        let level = plan.levels[0].scenario.as_ref().unwrap_or(&plan.base);
        let longest = (0..plan.trials())
            .map(|k| samples(s.periods, draw_world(plan, level, k).orbit.elements().period_s(), s.sample_rate_hz))
            .max()
            .unwrap_or(0);
        let df_hz = s.sample_rate_hz / longest as f64;
        Self { plan, manifest, df_hz, bins: longest.div_ceil(2).saturating_sub(1) }
    }

    /// Empty envelopes on the campaign grid.
    pub fn envelopes(&self) -> TrackedEnvelopes {
        TrackedEnvelopes::zero(self.df_hz, self.bins)
    }

    /// Draw and run trial `index` (abandoned soon after `stop` is set).
    pub fn run_trial(&self, index: u64, stop: Option<&AtomicBool>) -> SpectrumTrial {
        let mut record =
            SpectrumRecord { index, level: 0, seed: 0, dispersed: None, metrics: None, status: "failed".into(), reason: None };
        let fail = |mut record: SpectrumRecord, reason: String| {
            record.reason = Some(reason);
            SpectrumTrial { record, result: None, interrupted: false }
        };
        let level = match &self.plan.levels[0].scenario {
            Ok(s) => s,
            Err(reason) => return fail(record, reason.clone()),
        };
        let (scn, dispersed) = draw_trial(self.plan, level, index);
        (record.seed, record.dispersed) = (scn.seed, Some(dispersed));
        let setup = match scn.validate().and_then(|_| TrialSetup::from_scenario(&scn, index)) {
            Ok(s) => s,
            Err(e) => return fail(record, format!("invalid dispersion: {e}")),
        };
        let m = &self.manifest;
        let Some(result) = run_trial_until(&setup, m.periods, m.sample_rate_hz, stop) else {
            record.reason = Some("interrupted by SIGINT/SIGTERM".into());
            return SpectrumTrial { record, result: None, interrupted: true };
        };
        let metrics = metrics_of(&result);
        record.reason = non_finite(&result);
        if record.reason.is_none() {
            record.status = "ok".into();
        }
        SpectrumTrial { record: SpectrumRecord { metrics: Some(metrics), ..record }, result: Some(result), interrupted: false }
    }
}

/// Why a trial's spectra are no result: a non-finite value.
fn non_finite(r: &TrialResult) -> Option<String> {
    let s = &r.spectra;
    [("total", &s.total), ("gravity_gradient", &s.gravity_gradient), ("drag", &s.drag), ("solar", &s.solar)]
        .into_iter()
        .find(|(_, sp)| sp.asd.iter().any(|v| !v.is_finite()))
        .map(|(name, _)| format!("non-finite {name} torque spectrum"))
}

fn metrics_of(t: &TrialResult) -> SpectrumMetrics {
    let (f, a) = t.spectra.total.peak();
    let el = &t.setup.elements;
    SpectrumMetrics {
        samples: t.samples,
        orbital_frequency_hz: t.orbital_frequency_hz,
        semi_major_axis_altitude_km: (el.semi_major_axis_m - R_EARTH_M) / 1e3,
        perigee_altitude_km: (el.semi_major_axis_m * (1.0 - el.eccentricity) - R_EARTH_M) / 1e3,
        eccentricity: el.eccentricity,
        inclination_deg: el.inclination_rad.to_degrees(),
        epoch_jd: t.setup.epoch.jd_utc(),
        peak_frequency_hz: f,
        peak_asd_unm_per_rthz: a,
        band_fraction_0p1_to_10_mhz: t.spectra.total.band_fraction(BAND_LO_HZ, BAND_HI_HZ),
        rms_total_unm: t.rms_total_nm * 1e6,
        rms_gravity_gradient_unm: t.rms_by_source_nm[0] * 1e6,
        rms_drag_unm: t.rms_by_source_nm[1] * 1e6,
        rms_solar_unm: t.rms_by_source_nm[2] * 1e6,
        shadow_fraction: t.shadow_fraction,
    }
}

impl SpectrumPlan<'_> {
    /// The manifest of a run of this campaign (or of its shard `[i, n]`),
    /// without its [`Manifest::plan`] (the caller adds [`Plan::source`]).
    pub fn manifest_for(&self, shard: Option<[u64; 2]>, work: crate::campaign::Work, interrupted_after: Option<u64>) -> Manifest {
        Manifest {
            campaign: self.plan.file.name.clone(),
            kind: Kind::Spectrum,
            spectrum: Some(self.manifest),
            digest: self.plan.digest.clone(),
            trials: self.plan.trials(),
            shard,
            levels: self.plan.levels.iter().map(|l| l.info.clone()).collect(),
            work,
            interrupted_after,
            plan: None,
            trials_sha256: None,
        }
    }
}
