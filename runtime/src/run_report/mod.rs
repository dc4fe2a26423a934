//! What a closed-loop run reports: per-tick metrics, the summary, the
//! trajectory CSV, the pointing plot, and the determinism digest.

mod accumulators;
mod blame;
mod blame_summary;
mod digest;
mod latency;
mod metrics;
mod misses;
mod resolved;
mod span_trace;
mod stats;
mod summary;
mod summary_parts;
mod trajectory;
mod verdict;
mod wheel_stats;

pub use blame::{Blamer, Cause, MissClass, Spans, TickBlame, CAUSES};
pub use blame_summary::{BlameSummary, ClassBlame, PerCause};
pub use digest::{digest_log, Digester};
pub use latency::{hop_ns, DeadlineSummary, Latency, Percentiles, HISTOGRAMS, MISSED_TICKS_LISTED};
pub use metrics::{estimate_status, estimate_status_of, tick_metrics, TickMetrics, TruthFrame};
pub use misses::{MissRow, MissesWriter, MISSES_COLUMNS};
pub use resolved::{controller_law, sensors_summary};
pub use stats::{Counts, FiniteMean, Rms, RunStats, Window};
pub use summary::{DeadlineReport, RunSummary};
pub use summary_parts::{
    AlignmentSummary, BudgetUs, FlightModelSummary, GyroSummary, InertiaSummary, MpcSummary, PointingSummary, Processes,
    Rejected, SensorsSummary, SolveTimes, TelescopeSummary,
};
pub use trajectory::{
    LosTrace, PointingTrace, TrajectoryRow, TrajectoryWriter, WheelColumns, MAX_LOS_POINTS, MAX_POINTING_POINTS,
};
pub use verdict::{check_requirements, nees_warning, requirements_failure, RequirementCheck, NEES_STATES, NEES_WARN_FACTOR};
pub use wheel_stats::{WheelStats, WheelSummary, WheelTrace, MAX_WHEEL_POINTS};
