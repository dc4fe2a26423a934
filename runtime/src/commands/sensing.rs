//! `finepoint sensing`: the photon- and detector-noise budget of the
//! telescope's guide-star sensor, at one point or swept.

use super::CommandError;
use crate::output::OutputDir;
use crate::sensing_report::{grasp_sweep, rate_sweep};
use finepoint_plant::validate::{in_range, positive};
use finepoint_sensors::budget::SensingBudget;
use std::path::PathBuf;

/// What `finepoint sensing` was asked.
#[derive(Debug, Clone, PartialEq)]
pub struct SensingRequest {
    /// Aperture diameter, mm.
    pub aperture_mm: f64,
    /// Guide-star V magnitude.
    pub mag: f64,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Print JSON instead of text.
    pub json: bool,
    /// Write the rate sweep.
    pub rate_sweep: bool,
    /// Write the grasp sweep.
    pub grasp_sweep: bool,
    /// Field half-angle for the grasp sweep, degrees.
    pub fov_deg: f64,
    /// Limiting magnitude for the grasp sweep.
    pub limit_mag: f64,
    /// Output directory of the sweeps.
    pub out: Option<PathBuf>,
}

/// Validate with the CLI's option names.
pub fn validate(r: &SensingRequest) -> Result<(), CommandError> {
    positive("--aperture-mm", r.aperture_mm)?;
    in_range("--mag", r.mag, -30.0, 30.0)?;
    positive("--rate-hz", r.rate_hz)?;
    in_range("--fov-deg", r.fov_deg, 1e-6, 90.0)?;
    in_range("--limit-mag", r.limit_mag, 4.0861, 14.8891)?;
    if (r.rate_sweep || r.grasp_sweep) && r.out.is_none() {
        return Err(CommandError::Usage("--rate-sweep and --grasp-sweep write files: give --out DIR".into()));
    }
    Ok(())
}

/// Run the request, printing to stdout.
pub fn run(r: &SensingRequest) -> Result<(), CommandError> {
    validate(r)?;
    let budget = SensingBudget::default();
    let e = budget.single_star(r.aperture_mm, r.mag, r.rate_hz)?;
    if r.json {
        let v = serde_json::json!({"sigma_arcsec": e.sigma_arcsec(), "signal_e": e.signal_e, "snr": e.snr});
        println!("{v}");
    } else {
        println!("sensing budget: D = {} mm, m_V = {}, {} Hz (exposure {} s)", r.aperture_mm, r.mag, r.rate_hz, 1.0 / r.rate_hz);
        println!("  per-axis 1σ error  {:.5} arcsec", e.sigma_arcsec());
        println!("  signal             {:.1} e⁻", e.signal_e);
        println!("  SNR                {:.2}", e.snr);
    }
    if let Some(dir) = &r.out {
        let out = OutputDir::create(dir)?;
        let mut written = Vec::new();
        if r.rate_sweep {
            written.extend(rate_sweep(&budget, r.mag, &out)?);
        }
        if r.grasp_sweep {
            written.extend(grasp_sweep(&budget, r.fov_deg, r.limit_mag, r.rate_hz, &out)?);
        }
        for p in written {
            eprintln!("wrote {}", p.display());
        }
    }
    Ok(())
}
