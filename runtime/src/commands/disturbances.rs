//! `finepoint disturbances`: the Monte Carlo disturbance-torque spectrum.

use super::CommandError;
use crate::disturbance_campaign::{run_campaign_until, write_outputs, CampaignOptions, HARMONIC_TOLERANCE};
use crate::output::OutputDir;
use finepoint_plant::spacecraft::InertiaDispersion;
use finepoint_plant::validate::{in_range, non_negative, ConfigError};
use std::path::PathBuf;

/// The inertia and CG dispersion from the CLI's units: `--inertia-pct`
/// (1σ of each principal moment, percent, 0–50), `--inertia-deg` (1σ
/// principal-axis rotation per axis, degrees, 0–90) and `--cg-offset-m`;
/// a rejected value names its option.
pub fn inertia_from_cli(inertia_pct: f64, inertia_deg: f64, cg_offset_m: f64) -> Result<InertiaDispersion, ConfigError> {
    in_range("--inertia-pct", inertia_pct, 0.0, 50.0)?;
    in_range("--inertia-deg", inertia_deg, 0.0, 90.0)?;
    non_negative("--cg-offset-m", cg_offset_m)?;
    Ok(InertiaDispersion { moment_sigma: inertia_pct / 100.0, axis_sigma_deg: inertia_deg, cg_offset_m })
}

/// What `finepoint disturbances` was asked.
#[derive(Debug, Clone)]
pub struct DisturbancesRequest {
    /// Campaign options.
    pub options: CampaignOptions,
    /// Output directory.
    pub out: PathBuf,
    /// Print summary.json to stdout instead of text.
    pub json: bool,
    /// Set by SIGINT/SIGTERM: the trials that finished are written, then exit 130/143.
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

/// Run the campaign, write its files, print its summary.
pub fn run(r: &DisturbancesRequest) -> Result<(), CommandError> {
    r.options.validate()?;
    let out = OutputDir::create(&r.out)?;
    let interrupted = || CommandError::Run(crate::scheduler::RunError::Interrupted { tick: 0 });
    let Some((result, stopped)) = run_campaign_until(&r.options, true, r.stop.as_deref())? else {
        eprintln!("disturbances interrupted before any trial finished: nothing written");
        return Err(interrupted());
    };
    let written = write_outputs(&result, &out)?;
    let s = &result.summary;
    if r.json {
        println!("{}", serde_json::to_string_pretty(s).expect("summary serialises"));
    } else {
        println!(
            "disturbance spectrum: {} trials, seed {}, {} orbital periods at {} Hz",
            s.trials, s.seed, s.periods, s.sample_rate_hz
        );
        println!("  mean orbital frequency   {:.4e} Hz", s.orbital_frequency_hz);
        println!(
            "  envelope peak            {:.4e} Hz  ({:.2} × orbital)  {:.3} µN·m/√Hz",
            s.peak_frequency_hz, s.peak_harmonic, s.peak_asd_unm_per_rthz
        );
        let p = &s.peak_by_source;
        println!(
            "  peak by source           gravity gradient {:.3e} Hz {:.3} | drag {:.3e} Hz {:.3} | solar {:.3e} Hz {:.3}",
            p.gravity_gradient.0, p.gravity_gradient.1, p.drag.0, p.drag.1, p.solar.0, p.solar.1
        );
        println!(
            "  energy in 0.1–10 mHz     {:.1} % (envelope), {:.1} % (median trial)",
            100.0 * s.band_fraction_0p1_to_10_mhz,
            100.0 * s.band_fraction_trial_median
        );
        println!("  median RMS torque        {:.4} µN·m", s.rms_total_median_unm);
        let c = &s.study_check;
        println!(
            "  study check              {}: peak {:.3} × f_orb ({} f_orb ± {:.0} %: {}), band fraction {:.4} (≥ {})",
            if c.passed { "pass" } else { "FAIL" },
            c.peak_to_orbital_ratio,
            c.nearest_harmonic,
            100.0 * HARMONIC_TOLERANCE,
            if c.peak_on_f_orb_or_2f_orb { "yes" } else { "no" },
            c.band_fraction_0p1_to_10_mhz,
            c.band_fraction_min
        );
        for h in &s.dominant_source_by_harmonic.harmonics {
            let a = &h.asd_study_unm_per_rthz;
            println!(
                "  {} f_orb dominant         {:<16} (gravity gradient {:.3}, drag {:.3}, solar {:.3})",
                h.harmonic,
                h.dominant.label(),
                a.gravity_gradient,
                a.drag,
                a.solar
            );
        }
        println!("  ASD units                {}", s.asd_units);
    }
    for p in written {
        eprintln!("wrote {}", p.display());
    }
    if stopped {
        eprintln!(
            "disturbances interrupted: {} of {} trials finished; the files above combine just those",
            result.trials.len(),
            r.options.trials
        );
        return Err(interrupted());
    }
    Ok(())
}
