//! `finepoint disturbances`: the Monte Carlo disturbance-torque spectrum.

use super::CommandError;
use crate::disturbance_campaign::{run_campaign_until, write_outputs, CampaignOptions};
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
    let Some((result, stopped)) = run_campaign_until(&r.options, true, r.stop.as_deref())? else {
        eprintln!("disturbances stopped before any trial finished: nothing written");
        return Err(CommandError::Interrupted("no disturbance trial had finished; nothing written".into()));
    };
    let written = write_outputs(&result, &out)?;
    let s = &result.summary;
    if r.json {
        println!("{}", serde_json::to_string_pretty(s).expect("summary serialises"));
    } else {
        print!("{}", s.text());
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
        return Err(CommandError::Interrupted(format!(
            "{} of {} disturbance trials finished and are written in {}",
            result.trials.len(),
            r.options.trials,
            r.out.display()
        )));
    }
    Ok(())
}
