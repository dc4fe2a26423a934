//! The finepoint command line: argument parsing and dispatch, nothing else.

mod bench_cli;
mod external_cli;

use clap::{Args, Parser, Subcommand};
use finepoint_plant::orbit::OrbitDispersion;
use finepoint_runtime::commands::{
    bench_ipc, bench_loop, bench_mpc, campaign, clean, disturbances, replay, run, scenario, sensing, CommandError, EXIT_SIGINT,
    EXIT_SIGTERM,
};
use finepoint_runtime::disturbance_campaign::CampaignOptions;
use finepoint_runtime::nodes::NodeError;
use finepoint_runtime::process::{run_child, watch_signals, ChildError, ChildOptions, Role, StopSignals};
use finepoint_runtime::scenario::{parse_overrides, Override};
use finepoint_runtime::scheduler::{IpcOptions, Mode};
use finepoint_runtime::transport::ipc::WaitStrategy;
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::Ordering;
use std::sync::Arc;

const EXIT_CODES: &str = "\
Exit codes:
  0    success
  1    the run failed: a node died or hung, a numeric fault, the guide star lost,
       a [requirements] limit not met, a replay that differs, campaign trials
       failed (or a level below --require-pass-rate), an output that could not
       be written while running (a full disk)
  2    usage or configuration error, found before anything runs: bad option, bad
       scenario or --set, missing, malformed or truncated file, an output path
       that cannot be written
  130  stopped by SIGINT (a second SIGINT exits at once, still removing shared memory)
  143  stopped by SIGTERM";

const RUN_HELP: &str = "\
trajectory.csv `status` codes (finepoint_msgs::status):
  0 solved          the MPC's QP solved; its command applied
  1 almost_solved   clarabel's AlmostSolved, applied (unless controller.accept_almost_solved = false)
  2 fallback        the QP failed; the LQR law's command applied instead
  3 lqr             the LQR law by design (controller.kind = \"lqr\"): no QP, not a failure
  4 held            paced mode: no command by the deadline; the last one held
  5 no_estimate     no valid estimate yet; zero torque
  6 late_fallback   paced mode: the solve reached its budget (time to the deadline less timing.publish_margin_s); the LQR law's command applied
  7 fast_path       controller.exact_fast_path: the unconstrained optimum met every constraint (it is the QP's solution); no QP solved

NEES (estimator.nees_mean): the estimation error squared, normalised by the
filter's own covariance, averaged over the run. A consistent filter shows the
number of states it covers: 15 for the full 15-state MEKF, 3 for attitude
alone. Much larger: overconfident (its covariance is too small); much smaller:
too pessimistic.

--set section.key=value (repeatable) changes one scenario key before the file
is validated, e.g. `--set controller.horizon=50 --set clock.duration_s=120`;
the overrides are recorded in the log header and the resolved scenario
(`finepoint scenario --resolve FILE --set …` prints it).";

/// The most `--spin-us` accepted: one second of polling per wait.
const MAX_SPIN_US: u64 = 1_000_000;

/// finepoint — a real-time software-in-the-loop runtime for nanosatellite fine pointing.
#[derive(Debug, Parser)]
#[command(name = "finepoint", version, about, long_about = None, after_help = EXIT_CODES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a closed-loop scenario (plant, sensors, MEKF, MPC/LQR) and report pointing
    #[command(after_help = RUN_HELP)]
    Run(RunArgs),
    /// Replay a recorded run and compare every estimate and command bit for bit
    Replay(ReplayArgs),
    /// Print a record log's header and per-channel counts, or export it as CSV
    Log(LogArgs),
    /// Photon- and detector-noise sensing budget of the telescope guide-star sensor
    Sensing(SensingArgs),
    /// Monte Carlo spectrum of the environmental disturbance torques (shortcut for a kind = "spectrum" campaign over the default scenario)
    Disturbances(DisturbancesArgs),
    /// Benchmarks: MPC solve time against the control-loop deadline; IPC cost against raw iceoryx2; loop rate and paced release jitter
    Bench {
        #[command(subcommand)]
        kind: bench_cli::BenchKind,
    },
    /// Monte Carlo campaign over dispersed orbits, spacecraft and sweeps (closed loop, or kind = "spectrum"); `campaign merge` combines shards
    Campaign(CampaignArgs),
    /// Remove the iceoryx2 files of finepoint runs whose process is gone
    Clean(CleanArgs),
    /// Print every scenario key with its default, unit and doc, or what a file resolves to
    Scenario(ScenarioArgs),
    /// Serve as a node process of an iceoryx2 run (started by `run`)
    #[command(hide = true)]
    Node(NodeArgs),
}

#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("what").required(true).args(["defaults", "resolve"])))]
struct ScenarioArgs {
    /// Print a complete scenario: every key, its default, unit and one-line doc
    #[arg(long)]
    defaults: bool,
    /// Print what this scenario file resolves to (every key, defaults filled in)
    #[arg(long, value_name = "FILE")]
    resolve: Option<PathBuf>,
    /// With --resolve: override one scenario key, e.g. `--set controller.horizon=50` (repeatable)
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE", requires = "resolve")]
    set: Vec<String>,
}

#[derive(Debug, Args)]
struct CleanArgs {
    /// Only list what would be removed
    #[arg(long)]
    dry_run: bool,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum TransportArg {
    /// Estimator and controller as separate processes over iceoryx2 shared memory
    Ipc,
    /// Threads and in-process channels
    Inproc,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum ModeArg {
    /// Wait for every command: deterministic, as fast as the nodes allow
    Lockstep,
    /// Release ticks at absolute wall-clock instants; count deadline misses
    Paced,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum RoleArg {
    Estimator,
    Controller,
    /// The far end of `bench ipc`'s ping-pongs (kind on stdin)
    #[value(hide = true)]
    BenchPong,
}

#[derive(Debug, Args)]
struct NodeArgs {
    /// Which node to serve
    #[arg(value_enum)]
    role: RoleArg,
    /// iceoryx2 prefix of the run
    #[arg(long)]
    prefix: String,
    /// Spin this long before blocking when waiting for input [µs]
    #[arg(long, default_value_t = 0)]
    spin_us: u64,
    /// Pin this process to a CPU
    #[arg(long)]
    cpu: Option<usize>,
    /// The scheduler's pid: the node stops when it is no longer its parent
    #[arg(long)]
    parent_pid: Option<u32>,
    /// Started by hand for `run --external`: announce with a Hello (see docs/wire-contract.md)
    #[arg(long)]
    external: bool,
    /// Ask for the real-time settings and report them before "ready" (passed by `run --realtime`)
    #[arg(long)]
    realtime: bool,
    /// A paced run's speedup: the controller gives each solve the time left to its command's deadline (passed by `run --mode paced`)
    #[arg(long)]
    paced_speedup: Option<f64>,
}

#[derive(Debug, Args)]
struct RunArgs {
    /// Scenario file (TOML), e.g. configs/paper-demo.toml
    scenario: PathBuf,
    /// Override one scenario key, e.g. `--set controller.horizon=50` (repeatable; validated like the file)
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    set: Vec<String>,
    /// How estimator and controller are connected
    #[arg(long, value_enum, default_value = "ipc")]
    transport: TransportArg,
    /// Lockstep (deterministic) or paced (wall-clock deadlines)
    #[arg(long, value_enum, default_value = "lockstep")]
    mode: ModeArg,
    /// Paced mode only: run this many times faster than real time [default: 1]
    #[arg(long, allow_negative_numbers = true)]
    speedup: Option<f64>,
    /// iceoryx2: poll this long before sleeping when waiting for a message [µs] (for dedicated cores)
    #[arg(long, default_value_t = 0)]
    spin_us: u64,
    /// iceoryx2: pin scheduler, estimator and controller to CPUs, e.g. `--pin 0,1,1`
    #[arg(long, value_delimiter = ',')]
    pin: Option<Vec<usize>>,
    /// Output directory (default out/<scenario name>)
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print summary.json to stdout instead of the text summary
    #[arg(long)]
    json: bool,
    /// Record every message of the run into this log (FILE.fplog)
    #[arg(long)]
    record: Option<PathBuf>,
    /// Also write the run as MCAP (FILE.mcap, for Foxglove and other MCAP readers): every channel, the truth and the latency split, per tick (docs/mcap.md)
    #[arg(long)]
    mcap: Option<PathBuf>,
    #[command(flatten)]
    external: external_cli::ExternalArgs,
    /// Ask for a 1 ns timer slack, SCHED_FIFO and mlockall (scheduler and nodes) where permitted; summary.json → realtime says what was got
    #[arg(long)]
    realtime: bool,
    /// Write the verdict as JUnit XML into this file (a case for the run and one per [requirements] key), for CI
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
}

#[derive(Debug, Args)]
struct ReplayArgs {
    /// The log written by `run --record`
    log: PathBuf,
    /// Also re-run plant and sensors from the recorded seeds and compare the sensor samples
    #[arg(long)]
    full: bool,
    /// How the replayed estimator and controller are connected
    #[arg(long, value_enum, default_value = "ipc")]
    transport: TransportArg,
    /// Write the verdict (identical or not) as JUnit XML into this file, for CI
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
}

#[derive(Debug, Args)]
struct LogArgs {
    /// The log written by `run --record`
    log: PathBuf,
    /// Export each channel as CSV into this directory
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Export the log as MCAP into this file (for Foxglove and other MCAP readers; docs/mcap.md)
    #[arg(long, conflicts_with = "scenario")]
    mcap: Option<PathBuf>,
    /// Print the recorded (resolved) scenario as TOML instead of the header
    #[arg(long, conflicts_with = "csv")]
    scenario: bool,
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
    /// Lowest semi-major-axis altitude of the dispersion [km]
    #[arg(long, default_value_t = 400.0, allow_negative_numbers = true)]
    alt_min_km: f64,
    /// Highest semi-major-axis altitude of the dispersion [km]
    #[arg(long, default_value_t = 600.0, allow_negative_numbers = true)]
    alt_max_km: f64,
    /// Largest eccentricity of the dispersion
    #[arg(long, default_value_t = 0.03, allow_negative_numbers = true)]
    ecc_max: f64,
    /// Distance of the centre of mass from the geometric centre [m]
    #[arg(long, default_value_t = 0.02, allow_negative_numbers = true)]
    cg_offset_m: f64,
    /// 1σ dispersion of each principal moment of inertia [%] (the study's figure: 20)
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    inertia_pct: f64,
    /// 1σ rotation of the principal axes, per axis [deg] (the study's figure: 20)
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    inertia_deg: f64,
    /// Output directory (spectrum.csv, spectrum.svg, trials.csv, summary.json)
    #[arg(long, default_value = "out/disturbances")]
    out: PathBuf,
    /// Print summary.json to stdout instead of the text summary
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
struct CampaignArgs {
    #[command(subcommand)]
    merge: Option<CampaignCommand>,
    /// Campaign file (TOML), e.g. configs/campaigns/pointing-vs-sensing.toml
    #[arg(required = true)]
    campaign: Option<PathBuf>,
    /// Override one key of the base scenario, e.g. `--set controller.horizon=50` (repeatable; give the same to every shard)
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    set: Vec<String>,
    /// Trials per level (default: the file's trials_per_level)
    #[arg(long)]
    trials: Option<u64>,
    /// Trials run at once (default: the machine's CPUs; at most 64 × the CPUs, never more than the trials to run)
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only the trials with index mod n = i, e.g. `--shard 0/4`
    #[arg(long, value_parser = campaign::parse_shard)]
    shard: Option<(u64, u64)>,
    /// Rerun only this global trial (give the campaign's --trials too) and write its run outputs into OUT/trial-K
    #[arg(long)]
    trial: Option<u64>,
    /// How each trial's estimator and controller are connected (closed loop; a spectrum trial has none)
    #[arg(long, value_enum, default_value = "inproc")]
    transport: CampaignTransportArg,
    /// Output directory (default out/campaign-<name>)
    #[arg(long)]
    out: Option<PathBuf>,
    /// With --trial: record every message of the trial into this log (FILE.fplog)
    #[arg(long)]
    record: Option<PathBuf>,
    /// Write the verdict as JUnit XML into this file (one case per trial: seed, level, digest; the failure names the reason), for CI
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
    /// Pass when every level's pass fraction is at least R (0 to 1) instead of when every trial passes
    #[arg(long, value_name = "R", value_parser = campaign::parse_pass_rate, allow_negative_numbers = true)]
    require_pass_rate: Option<f64>,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum CampaignTransportArg {
    /// Threads and in-process channels
    Inproc,
    /// Estimator and controller as separate processes over iceoryx2 shared memory
    Ipc,
    /// Estimator and controller called on the scheduler's thread (fastest; same results)
    Direct,
}

#[derive(Debug, Subcommand)]
enum CampaignCommand {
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

/// A usage error (exit 2).
fn usage(message: String) -> anyhow::Error {
    CommandError::Usage(message).into()
}

fn ipc_options(spin_us: u64, stop: &Signals, pin: Option<Vec<usize>>) -> anyhow::Result<IpcOptions> {
    if spin_us > MAX_SPIN_US {
        return Err(usage(format!("`--spin-us` = {spin_us} is not allowed: at most {MAX_SPIN_US} (1 s)")));
    }
    let wait = WaitStrategy::from_spin_us(spin_us);
    let pin = match pin {
        None => None,
        Some(v) if v.len() != 3 => {
            return Err(usage(format!("`--pin` takes three CPUs (scheduler,estimator,controller), got {}", v.len())))
        }
        Some(v) => {
            let ncpu = finepoint_runtime::process::online_cpus();
            if let Some(bad) = v.iter().find(|c| **c >= ncpu) {
                return Err(usage(format!("`--pin` names CPU {bad}, but this machine has CPUs 0..{}", ncpu - 1)));
            }
            Some([v[0], v[1], v[2]])
        }
    };
    let exe = std::env::current_exe()?;
    Ok(IpcOptions { exe, wait, stop: Some(Arc::clone(&stop.stop)), prefix: None, pin, external: Default::default() })
}

/// Parse `--set` arguments (a bad one is a usage error).
fn overrides(set: &[String]) -> anyhow::Result<Vec<Override>> {
    parse_overrides(set).map_err(usage)
}

/// What SIGINT and SIGTERM set (see `finepoint_runtime::process::watch_signals`).
type Signals = StopSignals;

fn dispatch(cli: Cli, signals: &mut Option<Signals>) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Replay(a) => {
            let sig = signals.insert(watch_signals()?);
            let transport = match a.transport {
                TransportArg::Inproc => run::Transport::Inproc,
                TransportArg::Ipc => run::Transport::Ipc(ipc_options(0, sig, None)?),
            };
            if !replay::run_replay(&a.log, &transport, a.full, Some(sig.stop.as_ref()), a.junit.as_deref())? {
                return Ok(ExitCode::FAILURE);
            }
        }
        Command::Log(a) => replay::run_log(&a.log, a.csv.as_ref(), a.mcap.as_ref(), a.scenario)?,
        Command::Scenario(a) => scenario::run(a.resolve.as_deref(), &overrides(&a.set)?)?,
        Command::Bench { kind: bench_cli::BenchKind::Mpc(a) } => {
            let set = overrides(a.set())?;
            if a.realtime() {
                let got = finepoint_runtime::process::realtime::apply(true);
                eprintln!("realtime: {}", got.text());
            }
            bench_mpc::run(&a.request(set))?
        }
        Command::Bench { kind: bench_cli::BenchKind::Ipc(a) } => {
            let sig = signals.insert(watch_signals()?);
            bench_ipc::run(&a.request(std::env::current_exe()?, Arc::clone(&sig.stop)))?;
        }
        Command::Bench { kind: bench_cli::BenchKind::Loop(a) } => {
            let set = overrides(a.set())?;
            let sig = signals.insert(watch_signals()?);
            let ipc = ipc_options(0, sig, None)?;
            bench_loop::run(&a.request(set, ipc))?
        }
        Command::Run(a) => {
            let set = overrides(&a.set)?;
            let speedup = match (a.mode, a.speedup) {
                (ModeArg::Paced, s) => s.unwrap_or(1.0),
                (ModeArg::Lockstep, None) => 1.0,
                (ModeArg::Lockstep, Some(_)) => {
                    return Err(usage(
                        "`--speedup` only applies with `--mode paced` (lockstep runs as fast as the nodes allow)".into(),
                    ))
                }
            };
            if !(speedup.is_finite() && speedup > 0.0) {
                return Err(usage(format!("`--speedup` = {speedup} is not allowed: a finite number > 0")));
            }
            if matches!(a.transport, TransportArg::Inproc) {
                if a.spin_us != 0 {
                    return Err(usage(
                        "`--spin-us` only applies with `--transport ipc` (inproc threads block on channels)".into(),
                    ));
                }
                if a.pin.is_some() {
                    return Err(usage("`--pin` only applies with `--transport ipc` (it pins the three processes)".into()));
                }
            }
            let sig = signals.insert(watch_signals()?);
            let transport = match a.transport {
                TransportArg::Inproc if !a.external.external.is_empty() => {
                    return Err(usage("`--external` needs `--transport ipc` (an external node is another process)".into()))
                }
                TransportArg::Inproc => run::Transport::Inproc,
                TransportArg::Ipc => {
                    let mut o = ipc_options(a.spin_us, sig, a.pin)?;
                    o.external = a.external.options(&a.scenario).map_err(usage)?;
                    run::Transport::Ipc(o)
                }
            };
            let mode = match a.mode {
                ModeArg::Lockstep => Mode::Lockstep,
                ModeArg::Paced => Mode::Paced { speedup },
            };
            let ok = run::run(&run::RunRequest {
                scenario: a.scenario,
                transport,
                mode,
                out: a.out,
                json: a.json,
                record: a.record,
                mcap: a.mcap,
                stop: Some(Arc::clone(&sig.stop)),
                overrides: set,
                realtime: a.realtime,
                junit: a.junit,
            })?;
            if !ok {
                return Ok(ExitCode::FAILURE);
            }
        }
        Command::Clean(a) => {
            clean::run(a.dry_run);
        }
        Command::Campaign(a) => {
            let ok = match (a.merge, a.campaign) {
                (Some(CampaignCommand::Merge { dirs, out }), _) => campaign::run_merge(&dirs, &out)?,
                (None, Some(file)) => {
                    let sig = signals.insert(watch_signals()?);
                    let transport = match a.transport {
                        CampaignTransportArg::Direct => campaign::TrialTransport::Direct,
                        CampaignTransportArg::Inproc => campaign::TrialTransport::Nodes(run::Transport::Inproc),
                        CampaignTransportArg::Ipc => {
                            campaign::TrialTransport::Nodes(run::Transport::Ipc(ipc_options(0, sig, None)?))
                        }
                    };
                    campaign::run(&campaign::CampaignRequest {
                        file,
                        trials: a.trials,
                        jobs: a.jobs,
                        shard: a.shard,
                        trial: a.trial,
                        transport,
                        out: a.out,
                        record: a.record,
                        stop: Some(Arc::clone(&sig.stop)),
                        overrides: overrides(&a.set)?,
                        junit: a.junit,
                        require_pass_rate: a.require_pass_rate,
                    })?
                }
                (None, None) => {
                    return Err(usage("`campaign` needs a campaign file (or `campaign merge DIR… --out DIR`)".into()))
                }
            };
            if !ok {
                return Ok(ExitCode::FAILURE);
            }
        }
        Command::Node(a) => {
            let role = match a.role {
                RoleArg::Estimator => Role::Estimator,
                RoleArg::Controller => Role::Controller,
                RoleArg::BenchPong => {
                    bench_ipc::serve_pong(&a.prefix, a.cpu, a.parent_pid)?;
                    return Ok(ExitCode::SUCCESS);
                }
            };
            let wait = WaitStrategy::from_spin_us(a.spin_us.min(MAX_SPIN_US));
            let opts = ChildOptions {
                wait,
                cpu: a.cpu,
                parent_pid: a.parent_pid,
                external: a.external,
                realtime: a.realtime,
                paced_speedup: a.paced_speedup,
            };
            match run_child(role, &a.prefix, &opts) {
                Ok(_) => {}
                // Told to stop by the scheduler: nothing to report.
                Err(ChildError::Node(NodeError::Stopped { reason: "SIGINT or SIGTERM", .. })) => {
                    return Ok(ExitCode::from(EXIT_SIGTERM))
                }
                Err(e) => return Err(e.into()),
            }
        }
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
        Command::Disturbances(a) => {
            let ok = disturbances::run(&disturbances::DisturbancesRequest {
                stop: Some(Arc::clone(&signals.insert(watch_signals()?).stop)),
                options: CampaignOptions {
                    trials: a.trials,
                    seed: a.seed,
                    periods: a.periods,
                    sample_rate_hz: a.sample_rate_hz,
                    orbit: OrbitDispersion {
                        altitude_min_km: a.alt_min_km,
                        altitude_max_km: a.alt_max_km,
                        eccentricity_max: a.ecc_max,
                        ..Default::default()
                    },
                    inertia: disturbances::inertia_from_cli(a.inertia_pct, a.inertia_deg, a.cg_offset_m)
                        .map_err(CommandError::from)?,
                },
                out: a.out,
                json: a.json,
            })?;
            if !ok {
                return Ok(ExitCode::FAILURE);
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The error and its causes, each cause printed once: a cause whose text
/// its parent's message already contains (thiserror's `{source}`) is skipped.
fn error_text(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !text.contains(&c) {
            text = format!("{text}: {c}");
        }
    }
    text
}

/// The exit code of an error (see `EXIT_CODES`).
fn exit_code(e: &anyhow::Error, signals: Option<&Signals>) -> u8 {
    let code = match e.downcast_ref::<CommandError>() {
        Some(c) => c.exit_code(),
        None => finepoint_runtime::commands::EXIT_FAILURE,
    };
    match signals {
        Some(s) if code == EXIT_SIGINT && s.term.load(Ordering::SeqCst) => EXIT_SIGTERM,
        _ => code,
    }
}

/// `-1` for a numeric option is its value (then refused by the option's
/// own check, naming it), not an unknown `-1` flag: in every subcommand.
fn negative_numbers(cmd: clap::Command) -> clap::Command {
    cmd.allow_negative_numbers(true).mut_subcommands(negative_numbers)
}

fn main() -> ExitCode {
    let mut signals = None;
    let matches = negative_numbers(<Cli as clap::CommandFactory>::command()).get_matches();
    let cli = match <Cli as clap::FromArgMatches>::from_arg_matches(&matches) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    match dispatch(cli, &mut signals) {
        Ok(code) => code,
        Err(e) => {
            // Not eprintln!, which panics when stderr is gone (a node whose
            // scheduler, the reader of its stderr, was killed).
            let _ = writeln!(std::io::stderr(), "error: {}", error_text(&e));
            ExitCode::from(exit_code(&e, signals.as_ref()))
        }
    }
}
