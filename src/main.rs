//! The finepoint command line: argument parsing and dispatch, nothing else.

use clap::{Args, Parser, Subcommand};
use finepoint_runtime::commands::{disturbances, run, sensing};
use finepoint_runtime::disturbance_campaign::CampaignOptions;
use std::path::PathBuf;
use std::process::ExitCode;

/// finepoint — a real-time software-in-the-loop runtime for nanosatellite fine pointing.
#[derive(Debug, Parser)]
#[command(name = "finepoint", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a closed-loop scenario (plant, sensors, MEKF, MPC/LQR) and report pointing
    Run(RunArgs),
    /// Photon- and detector-noise sensing budget of the telescope guide-star sensor
    Sensing(SensingArgs),
    /// Monte Carlo spectrum of the environmental disturbance torques
    Disturbances(DisturbancesArgs),
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum TransportArg {
    /// Threads and in-process channels
    Inproc,
}

#[derive(Debug, Args)]
struct RunArgs {
    /// Scenario file (TOML), e.g. configs/paper-demo.toml
    scenario: PathBuf,
    /// How estimator and controller are connected
    #[arg(long, value_enum, default_value = "inproc")]
    transport: TransportArg,
    /// Output directory (default out/<scenario name>)
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print summary.json to stdout instead of the text summary
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct SensingArgs {
    /// Aperture diameter [mm]
    #[arg(long, default_value_t = 85.0, allow_negative_numbers = true)]
    aperture_mm: f64,
    /// Guide-star V magnitude
    #[arg(long, default_value_t = 11.0, allow_negative_numbers = true)]
    mag: f64,
    /// Sample rate [Hz] (exposure = 1 / rate)
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    rate_hz: f64,
    /// Print {"sigma_arcsec", "signal_e", "snr"} as JSON
    #[arg(long)]
    json: bool,
    /// Write error vs sample rate for 8.5/25/85 mm (CSV + SVG) into --out
    #[arg(long)]
    rate_sweep: bool,
    /// Write all-starlight error vs grasp (CSV + SVG) into --out
    #[arg(long)]
    grasp_sweep: bool,
    /// Field of view half-angle for the grasp sweep [deg]
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    fov_deg: f64,
    /// Limiting magnitude for the grasp sweep
    #[arg(long, default_value_t = 13.0, allow_negative_numbers = true)]
    limit_mag: f64,
    /// Output directory for sweeps
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Debug, Args)]
struct DisturbancesArgs {
    /// Number of Monte Carlo trials
    #[arg(long, default_value_t = 20)]
    trials: u64,
    /// Campaign seed (trial i uses stream i)
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Orbital periods integrated per trial
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    periods: f64,
    /// Torque sample rate [Hz]
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    sample_rate_hz: f64,
    /// Output directory (spectrum.csv, spectrum.svg, trials.csv, summary.json)
    #[arg(long, default_value = "out/disturbances")]
    out: PathBuf,
    /// Print summary.json to stdout instead of the text summary
    #[arg(long)]
    json: bool,
}

fn dispatch(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run(a) => run::run(&run::RunRequest {
            scenario: a.scenario,
            transport: match a.transport {
                TransportArg::Inproc => run::Transport::Inproc,
            },
            out: a.out,
            json: a.json,
        })?,
        Command::Sensing(a) => sensing::run(&sensing::SensingRequest {
            aperture_mm: a.aperture_mm,
            mag: a.mag,
            rate_hz: a.rate_hz,
            json: a.json,
            rate_sweep: a.rate_sweep,
            grasp_sweep: a.grasp_sweep,
            fov_deg: a.fov_deg,
            limit_mag: a.limit_mag,
            out: a.out,
        })?,
        Command::Disturbances(a) => disturbances::run(&disturbances::DisturbancesRequest {
            options: CampaignOptions {
                trials: a.trials,
                seed: a.seed,
                periods: a.periods,
                sample_rate_hz: a.sample_rate_hz,
                ..Default::default()
            },
            out: a.out,
            json: a.json,
        })?,
    }
    Ok(())
}

fn main() -> ExitCode {
    match dispatch(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
