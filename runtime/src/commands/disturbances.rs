//! `finepoint disturbances`: the Monte Carlo disturbance-torque spectrum.

use super::CommandError;
use crate::disturbance_campaign::{run_campaign, write_outputs, CampaignOptions};
use crate::output::OutputDir;
use std::path::PathBuf;

/// What `finepoint disturbances` was asked.
#[derive(Debug, Clone)]
pub struct DisturbancesRequest {
    /// Campaign options.
    pub options: CampaignOptions,
    /// Output directory.
    pub out: PathBuf,
    /// Print summary.json to stdout instead of text.
    pub json: bool,
}

/// Run the campaign, write its files, print its summary.
pub fn run(r: &DisturbancesRequest) -> Result<(), CommandError> {
    r.options.validate()?;
    let out = OutputDir::create(&r.out)?;
    let result = run_campaign(&r.options, true)?;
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
    }
    for p in written {
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
