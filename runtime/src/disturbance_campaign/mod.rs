//! The disturbance-spectrum campaign (`finepoint disturbances`): N trials
//! drawn from the campaign dispersion (orbit, epoch, inertia, CG offset,
//! attitude), each integrated for a number of orbital periods at inertially
//! fixed attitude; the disturbance torque's one-sided ASD per trial and the
//! maximum over trials per frequency bin, as the study plotted it (its
//! normalisation, √2 above the conventional one-sided ASD); and the study's
//! shape check on that envelope ([`StudyCheck`], [`DominantSources`]).

mod check;
mod report;
mod trial;

pub use check::{
    DominantSources, HarmonicSources, Source, SourceAsd, StudyCheck, ASD_UNITS, BAND_FRACTION_MIN, BAND_HI_HZ, BAND_LO_HZ,
    HARMONICS_NAMED, HARMONIC_TOLERANCE,
};
pub use report::{write_outputs, SpectrumRow, Summary, TrialRow, SPECTRUM_CSV_COMMENT};
pub use trial::{run_trial, run_trial_until, TrialResult, TrialSetup};

use crate::progress;
use crate::spectrum::Spectrum;
use finepoint_plant::orbit::OrbitDispersion;
use finepoint_plant::spacecraft::{InertiaDispersion, Spacecraft};
use finepoint_plant::validate::{in_range, ConfigError};
use rayon::prelude::*;

/// What a campaign needs.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignOptions {
    /// Number of trials (≥ 1).
    pub trials: u64,
    /// Campaign seed; trial i uses stream i of it.
    pub seed: u64,
    /// Orbital periods integrated per trial (default 10).
    pub periods: f64,
    /// Torque sample rate F_s, Hz (default 1).
    pub sample_rate_hz: f64,
    /// Orbit and epoch dispersion.
    pub orbit: OrbitDispersion,
    /// Inertia and CG dispersion.
    pub inertia: InertiaDispersion,
    /// The nominal spacecraft.
    pub spacecraft: Spacecraft,
}

impl Default for CampaignOptions {
    fn default() -> Self {
        Self {
            trials: 20,
            seed: 1,
            periods: 10.0,
            sample_rate_hz: 1.0,
            orbit: OrbitDispersion::default(),
            inertia: InertiaDispersion::default(),
            spacecraft: Spacecraft::default(),
        }
    }
}

impl CampaignOptions {
    /// Reject values the campaign cannot run with; keys are CLI option names.
    pub fn validate(&self) -> Result<(), ConfigError> {
        in_range("--trials", self.trials as f64, 1.0, 1e6)?;
        in_range("--periods", self.periods, 1.0, 1000.0)?;
        in_range("--sample-rate-hz", self.sample_rate_hz, 1e-3, 100.0)?;
        let cli = |e: ConfigError, opt: &str| ConfigError { key: opt.to_string(), ..e };
        self.orbit.validate().map_err(|e| match e.key.as_str() {
            "altitude_min_km" => cli(e, "--alt-min-km"),
            "altitude_max_km" => cli(e, "--alt-max-km"),
            "eccentricity_max" => cli(e, "--ecc-max"),
            _ => e.under("orbit"),
        })?;
        self.inertia.validate().map_err(|e| match e.key.as_str() {
            "cg_offset_m" => cli(e, "--cg-offset-m"),
            "axis_sigma_deg" => cli(e, "--inertia-deg"),
            // The CLI takes this one in percent.
            "moment_sigma" => {
                ConfigError::new("--inertia-pct", 100.0 * self.inertia.moment_sigma, "a finite number in [0, 50] (percent)")
            }
            _ => e.under("inertia"),
        })?;
        Ok(())
    }
}

/// Per-source maximum envelopes on the common grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelopes {
    /// Total disturbance torque.
    pub total: Spectrum,
    /// Gravity gradient alone.
    pub gravity_gradient: Spectrum,
    /// Drag alone.
    pub drag: Spectrum,
    /// Solar pressure alone.
    pub solar: Spectrum,
}

/// Everything a campaign produced.
#[derive(Debug, Clone)]
pub struct CampaignResult {
    /// Per-trial results, in trial order.
    pub trials: Vec<TrialResult>,
    /// Max-over-trials spectra.
    pub envelopes: Envelopes,
    /// The summary numbers.
    pub summary: Summary,
}

fn envelope(trials: &[TrialResult], pick: impl Fn(&TrialResult) -> &Spectrum) -> Spectrum {
    // The finest grid among the trials: the longest record.
    let finest = trials.iter().map(&pick).min_by(|a, b| a.df_hz.total_cmp(&b.df_hz)).expect("at least one trial");
    let (df, len) = (finest.df_hz, finest.asd.len());
    let mut env = Spectrum { df_hz: df, asd: vec![0.0; len] };
    for t in trials {
        env.max_with(&pick(t).resample(df, len));
    }
    env
}

/// Run every trial (in parallel on all cores) and combine them.
pub fn run_campaign(opts: &CampaignOptions, show_progress: bool) -> Result<CampaignResult, ConfigError> {
    Ok(run_campaign_until(opts, show_progress, None)?.expect("without a stop flag every trial (≥ 1) runs").0)
}

/// As [`run_campaign`], stopped soon after `stop` is set: then no new trial
/// starts, running ones are abandoned, and the result combines the trials
/// that finished (`true` beside it says it was stopped). Stopped before any
/// trial finished: `Ok(None)`.
pub fn run_campaign_until(
    opts: &CampaignOptions,
    show_progress: bool,
    stop: Option<&std::sync::atomic::AtomicBool>,
) -> Result<Option<(CampaignResult, bool)>, ConfigError> {
    opts.validate()?;
    let bar = progress::bar(opts.trials, "disturbance trials", show_progress);
    let stopped = || stop.is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed));
    let trials: Vec<Option<TrialResult>> = (0..opts.trials)
        .into_par_iter()
        .map(|i| {
            if stopped() {
                return None;
            }
            let r = run_trial_until(&TrialSetup::draw(opts, i), opts.periods, opts.sample_rate_hz, stop);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let interrupted = trials.iter().any(Option::is_none);
    let trials: Vec<TrialResult> = trials.into_iter().flatten().collect();
    if trials.is_empty() {
        return Ok(None);
    }
    let envelopes = Envelopes {
        total: envelope(&trials, |t| &t.spectra.total),
        gravity_gradient: envelope(&trials, |t| &t.spectra.gravity_gradient),
        drag: envelope(&trials, |t| &t.spectra.drag),
        solar: envelope(&trials, |t| &t.spectra.solar),
    };
    let finished = CampaignOptions { trials: trials.len() as u64, ..opts.clone() };
    let mut summary = Summary::from_results(&finished, &trials, &envelopes);
    (summary.trials_requested, summary.interrupted) = (opts.trials, interrupted);
    Ok(Some((CampaignResult { trials, envelopes, summary }, interrupted)))
}
