//! Closed-loop SIL campaigns (`finepoint campaign`): a base scenario, the
//! dispersions of the *true* spacecraft and world (orbit and epoch, inertia
//! and centre of mass, initial error), flight-model mismatch knobs and sweep
//! axes over any numeric scenario key (an axis may set linked keys from its
//! value, [`LinkedKey`]; summary.svg plots against the swept value when the
//! sweep leaves the sensing error unchanged). Trial `i`'s seed and draws derive from
//! the campaign seed and `i` alone, so any trial reruns by itself; `--shard
//! i/n` runs trials with index mod n = i, and [`merge`] recombines shards
//! into exactly the unsharded result.
//!
//! A campaign file's `kind` says what a trial is: a closed-loop run
//! (default) or, for `kind = "spectrum"`, a disturbance-spectrum trial
//! (`crate::disturbance_campaign`) — drawn by the same [`draw_trial`], run
//! by the same [`run_pool`], sharded and checked by the same
//! [`collect_shards`].
//!
//! The plant is dispersed, the flight model is not: a trial's drawn truth
//! goes to the scenario's `[true_spacecraft]`, `[spacecraft]` stays nominal.
//!
//! ```no_run
//! use finepoint_runtime::campaign::Plan;
//! let plan = Plan::load("configs/campaigns/pointing-vs-sensing.toml".as_ref(), Some(2)).unwrap();
//! println!("{} levels × {} trials, digest {}", plan.levels.len(), plan.trials_per_level, plan.digest);
//! ```

mod config;
mod direct;
mod dispersion;
mod dotted;
mod draw;
mod figure;
mod kind;
mod merge;
mod merge_error;
mod plan;
mod pool;
mod report;
pub(crate) use report::parse_json_lines;
mod stats;
mod summary;
mod sweep;
mod trial;
mod verdict;
mod verify;

pub use config::{
    CampaignFile, FlightMismatchConfig, Geometric, InitialDispersionConfig, Kind, LinkedKey, OrbitDispersionConfig,
    SpacecraftDispersionConfig, SpectrumConfig, SweepAxis,
};
pub use direct::run_direct;
pub use dotted::{set_dotted, DottedKeyError};
pub use draw::{draw_trial, draw_world, epoch_string, Dispersed, WorldDraw};
pub use merge::{check_out, collect_shards, merge, MergeError, Shards};
pub use plan::{Level, LevelInfo, Plan};
pub use pool::{run_pool, PoolRun, TrialOutcome};
pub use report::{parse_lines, sha256_hex, write_outputs, write_trials, Manifest, PlanSource, SpectrumManifest, Work};
pub use summary::{
    summarise, CampaignSummary, CsvRow, LevelSummary, LineCheck, LineMetrics, Stats, SweepPoint, Throughput, TrialLine,
};
pub use trial::{TrialMetrics, TrialRecord};
pub use verdict::{below_pass_rate, parse_pass_rate, wilson_interval, Z_95};

use finepoint_plant::validate::ConfigError;
use std::path::PathBuf;

/// Why a campaign could not be loaded, run or merged.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    /// The campaign file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The TOML is malformed, has an unknown key or a value of the wrong type.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// toml's message (line, column, key).
        message: String,
    },
    /// A value is out of range.
    #[error("{path}: {source}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The rejected key.
        source: ConfigError,
    },
    /// A sweep or flight-model key cannot be set on the base scenario.
    #[error("{path}: `{key}`: {message}")]
    Key {
        /// The campaign file.
        path: PathBuf,
        /// The campaign file's key.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// The base scenario could not be loaded.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// A bad option.
    #[error("{0}")]
    Usage(String),
    /// An output could not be written.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    /// A trials.jsonl line is not a trial record.
    #[error("{path}:{line}: not a trial record: {message}")]
    TrialLine {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// The parser's message.
        message: String,
    },
    /// Shards could not be merged.
    #[error(transparent)]
    Merge(#[from] MergeError),
}

impl CampaignError {
    /// The process exit code: 2 for a bad campaign, file or option (usage or
    /// configuration) and an output directory that cannot be written (found
    /// before the run), 1 for an output that could not be written after it.
    pub fn exit_code(&self) -> u8 {
        match self {
            CampaignError::Output(e) if !e.before_writing() => crate::exit::EXIT_FAILURE,
            _ => crate::exit::EXIT_USAGE,
        }
    }
}
