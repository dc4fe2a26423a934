//! The command line's arguments: the top-level `Cli`, its subcommands and
//! the arguments of `run`, `replay`, `log`, `scenario`, `clean` and `node`
//! (parsing only; [`crate::dispatch`] does the work).

use crate::study_args::{CampaignArgs, DisturbancesArgs, SensingArgs};
use crate::{bench_cli, external_cli};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

pub(crate) const EXIT_CODES: &str = "\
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

pub(crate) const RUN_HELP: &str = "\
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

/// finepoint — a real-time software-in-the-loop runtime for nanosatellite fine pointing.
#[derive(Debug, Parser)]
#[command(name = "finepoint", version, about, long_about = None, after_help = EXIT_CODES)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Debug, Subcommand)]
pub(crate) enum Command {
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
pub(crate) struct ScenarioArgs {
    /// Print a complete scenario: every key, its default, unit and one-line doc
    #[arg(long)]
    pub(crate) defaults: bool,
    /// Print what this scenario file resolves to (every key, defaults filled in)
    #[arg(long, value_name = "FILE")]
    pub(crate) resolve: Option<PathBuf>,
    /// With --resolve: override one scenario key, e.g. `--set controller.horizon=50` (repeatable)
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE", requires = "resolve")]
    pub(crate) set: Vec<String>,
}

#[derive(Debug, Args)]
pub(crate) struct CleanArgs {
    /// Only list what would be removed
    #[arg(long)]
    pub(crate) dry_run: bool,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub(crate) enum TransportArg {
    /// Estimator and controller as separate processes over iceoryx2 shared memory
    Ipc,
    /// Threads and in-process channels
    Inproc,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub(crate) enum ModeArg {
    /// Wait for every command: deterministic, as fast as the nodes allow
    Lockstep,
    /// Release ticks at absolute wall-clock instants; count deadline misses
    Paced,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub(crate) enum RoleArg {
    Estimator,
    Controller,
    /// The far end of `bench ipc`'s ping-pongs (kind on stdin)
    #[value(hide = true)]
    BenchPong,
}

#[derive(Debug, Args)]
pub(crate) struct NodeArgs {
    /// Which node to serve
    #[arg(value_enum)]
    pub(crate) role: RoleArg,
    /// iceoryx2 prefix of the run
    #[arg(long)]
    pub(crate) prefix: String,
    /// Spin this long before blocking when waiting for input [µs]
    #[arg(long, default_value_t = 0)]
    pub(crate) spin_us: u64,
    /// Pin this process to a CPU
    #[arg(long)]
    pub(crate) cpu: Option<usize>,
    /// The scheduler's pid: the node stops when it is no longer its parent
    #[arg(long)]
    pub(crate) parent_pid: Option<u32>,
    /// Started by hand for `run --external`: announce with a Hello (see docs/wire-contract.md)
    #[arg(long)]
    pub(crate) external: bool,
    /// Ask for the real-time settings and report them before "ready" (passed by `run --realtime`)
    #[arg(long)]
    pub(crate) realtime: bool,
    /// A paced run's speedup: the controller gives each solve the time left to its command's deadline (passed by `run --mode paced`)
    #[arg(long)]
    pub(crate) paced_speedup: Option<f64>,
}

#[derive(Debug, Args)]
pub(crate) struct RunArgs {
    /// Scenario file (TOML), e.g. configs/paper-demo.toml
    pub(crate) scenario: PathBuf,
    /// Override one scenario key, e.g. `--set controller.horizon=50` (repeatable; validated like the file)
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub(crate) set: Vec<String>,
    /// How estimator and controller are connected
    #[arg(long, value_enum, default_value = "ipc")]
    pub(crate) transport: TransportArg,
    /// Lockstep (deterministic) or paced (wall-clock deadlines)
    #[arg(long, value_enum, default_value = "lockstep")]
    pub(crate) mode: ModeArg,
    /// Paced mode only: run this many times faster than real time [default: 1]
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) speedup: Option<f64>,
    /// iceoryx2: poll this long before sleeping when waiting for a message [µs] (for dedicated cores)
    #[arg(long, default_value_t = 0)]
    pub(crate) spin_us: u64,
    /// iceoryx2: pin scheduler, estimator and controller to CPUs, e.g. `--pin 0,1,1`
    #[arg(long, value_delimiter = ',')]
    pub(crate) pin: Option<Vec<usize>>,
    /// Output directory (default out/<scenario name>)
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Print summary.json to stdout instead of the text summary
    #[arg(long)]
    pub(crate) json: bool,
    /// Record every message of the run into this log (FILE.fplog)
    #[arg(long)]
    pub(crate) record: Option<PathBuf>,
    /// Also write the run as MCAP (FILE.mcap, for Foxglove and other MCAP readers): every channel, the truth and the latency split, per tick (docs/mcap.md)
    #[arg(long)]
    pub(crate) mcap: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) external: external_cli::ExternalArgs,
    /// Ask for a 1 ns timer slack, SCHED_FIFO and mlockall (scheduler and nodes) where permitted; summary.json → realtime says what was got
    #[arg(long)]
    pub(crate) realtime: bool,
    /// Write the verdict as JUnit XML into this file (a case for the run and one per [requirements] key), for CI
    #[arg(long, value_name = "FILE")]
    pub(crate) junit: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub(crate) struct ReplayArgs {
    /// The log written by `run --record`
    pub(crate) log: PathBuf,
    /// Also re-run plant and sensors from the recorded seeds and compare the sensor samples
    #[arg(long)]
    pub(crate) full: bool,
    /// How the replayed estimator and controller are connected
    #[arg(long, value_enum, default_value = "ipc")]
    pub(crate) transport: TransportArg,
    /// Write the verdict (identical or not) as JUnit XML into this file, for CI
    #[arg(long, value_name = "FILE")]
    pub(crate) junit: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub(crate) struct LogArgs {
    /// The log written by `run --record`
    pub(crate) log: PathBuf,
    /// Export each channel as CSV into this directory
    #[arg(long)]
    pub(crate) csv: Option<PathBuf>,
    /// Export the log as MCAP into this file (for Foxglove and other MCAP readers; docs/mcap.md)
    #[arg(long, conflicts_with = "scenario")]
    pub(crate) mcap: Option<PathBuf>,
    /// Print the recorded (resolved) scenario as TOML instead of the header
    #[arg(long, conflicts_with = "csv")]
    pub(crate) scenario: bool,
}
