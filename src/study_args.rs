//! The arguments of the studies: `sensing`, `disturbances` and `campaign`
//! (parsing only; [`crate::dispatch`] does the work).

use clap::{Args, Subcommand};
use finepoint_runtime::commands::campaign;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub(crate) struct SensingArgs {
    /// Aperture diameter [mm]
    #[arg(long, default_value_t = 85.0, allow_negative_numbers = true)]
    pub(crate) aperture_mm: f64,
    /// Guide-star V magnitude
    #[arg(long, default_value_t = 11.0, allow_negative_numbers = true)]
    pub(crate) mag: f64,
    /// Sample rate [Hz] (exposure = 1 / rate)
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub(crate) rate_hz: f64,
    /// Print {"sigma_arcsec", "signal_e", "snr"} as JSON
    #[arg(long)]
    pub(crate) json: bool,
    /// Write error vs sample rate for 8.5/25/85 mm (CSV + SVG) into --out
    #[arg(long)]
    pub(crate) rate_sweep: bool,
    /// Write all-starlight error vs grasp (CSV + SVG) into --out
    #[arg(long)]
    pub(crate) grasp_sweep: bool,
    /// Field of view half-angle for the grasp sweep [deg]
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub(crate) fov_deg: f64,
    /// Limiting magnitude for the grasp sweep
    #[arg(long, default_value_t = 13.0, allow_negative_numbers = true)]
    pub(crate) limit_mag: f64,
    /// Output directory for sweeps
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub(crate) struct DisturbancesArgs {
    /// Number of Monte Carlo trials
    #[arg(long, default_value_t = 20)]
    pub(crate) trials: u64,
    /// Campaign seed (trial i uses stream i)
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Orbital periods integrated per trial
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub(crate) periods: f64,
    /// Torque sample rate [Hz]
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub(crate) sample_rate_hz: f64,
    /// Lowest semi-major-axis altitude of the dispersion [km]
    #[arg(long, default_value_t = 400.0, allow_negative_numbers = true)]
    pub(crate) alt_min_km: f64,
    /// Highest semi-major-axis altitude of the dispersion [km]
    #[arg(long, default_value_t = 600.0, allow_negative_numbers = true)]
    pub(crate) alt_max_km: f64,
    /// Largest eccentricity of the dispersion
    #[arg(long, default_value_t = 0.03, allow_negative_numbers = true)]
    pub(crate) ecc_max: f64,
    /// Distance of the centre of mass from the geometric centre [m]
    #[arg(long, default_value_t = 0.02, allow_negative_numbers = true)]
    pub(crate) cg_offset_m: f64,
    /// 1σ dispersion of each principal moment of inertia [%] (the study's figure: 20)
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub(crate) inertia_pct: f64,
    /// 1σ rotation of the principal axes, per axis [deg] (the study's figure: 20)
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub(crate) inertia_deg: f64,
    /// Output directory (spectrum.csv, spectrum.svg, trials.csv, summary.json)
    #[arg(long, default_value = "out/disturbances")]
    pub(crate) out: PathBuf,
    /// Print summary.json to stdout instead of the text summary
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub(crate) struct CampaignArgs {
    #[command(subcommand)]
    pub(crate) merge: Option<CampaignCommand>,
    /// Campaign file (TOML), e.g. configs/campaigns/pointing-vs-sensing.toml
    #[arg(required = true)]
    pub(crate) campaign: Option<PathBuf>,
    /// Override one key of the base scenario, e.g. `--set controller.horizon=50` (repeatable; give the same to every shard)
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub(crate) set: Vec<String>,
    /// Trials per level (default: the file's trials_per_level)
    #[arg(long)]
    pub(crate) trials: Option<u64>,
    /// Trials run at once (default: the machine's CPUs; at most 64 × the CPUs, never more than the trials to run)
    #[arg(long)]
    pub(crate) jobs: Option<usize>,
    /// Run only the trials with index mod n = i, e.g. `--shard 0/4`
    #[arg(long, value_parser = campaign::parse_shard)]
    pub(crate) shard: Option<(u64, u64)>,
    /// Rerun only this global trial (give the campaign's --trials too) and write its run outputs into OUT/trial-K
    #[arg(long)]
    pub(crate) trial: Option<u64>,
    /// How each trial's estimator and controller are connected (closed loop; a spectrum trial has none)
    #[arg(long, value_enum, default_value = "inproc")]
    pub(crate) transport: CampaignTransportArg,
    /// Output directory (default out/campaign-<name>)
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// With --trial: record every message of the trial into this log (FILE.fplog)
    #[arg(long)]
    pub(crate) record: Option<PathBuf>,
    /// Write the verdict as JUnit XML into this file (one case per trial: seed, level, digest; the failure names the reason), for CI
    #[arg(long, value_name = "FILE")]
    pub(crate) junit: Option<PathBuf>,
    /// Pass when every level's pass fraction is at least R (0 to 1) instead of when every trial passes
    #[arg(long, value_name = "R", value_parser = campaign::parse_pass_rate, allow_negative_numbers = true)]
    pub(crate) require_pass_rate: Option<f64>,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub(crate) enum CampaignTransportArg {
    /// Threads and in-process channels
    Inproc,
    /// Estimator and controller as separate processes over iceoryx2 shared memory
    Ipc,
    /// Estimator and controller called on the scheduler's thread (fastest; same results)
    Direct,
}

#[derive(Debug, Subcommand)]
pub(crate) enum CampaignCommand {
    /// Merge shard outputs (OUT/shard-*) into the unsharded result
    Merge {
        /// Shard output directories
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where the merged outputs go
        #[arg(long)]
        out: PathBuf,
    },
}
