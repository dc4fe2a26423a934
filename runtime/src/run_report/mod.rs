//! What a closed-loop run reports: per-tick metrics, the summary, the
//! trajectory CSV, the pointing plot, and the determinism digest.

mod digest;
mod latency;
mod metrics;
mod resolved;
mod span_trace;
mod stats;
mod summary;
mod trajectory;
mod wheel_stats;

pub use digest::{digest_log, Digester};
pub use latency::{DeadlineSummary, Latency, Percentiles, HISTOGRAMS, MISSED_TICKS_LISTED};
pub use metrics::{tick_metrics, TickMetrics, TruthFrame};
pub use resolved::{controller_law, sensors_summary};
pub use stats::{Counts, FiniteMean, Rms, RunStats, Window};
pub use summary::{
    AlignmentSummary, FlightModelSummary, GyroSummary, InertiaSummary, MpcSummary, PointingSummary, Processes, Rejected,
    RunSummary, SensorsSummary, SolveTimes, TelescopeSummary,
};
pub use trajectory::{
    LosTrace, PointingTrace, TrajectoryRow, TrajectoryWriter, WheelColumns, MAX_LOS_POINTS, MAX_POINTING_POINTS,
};
pub use wheel_stats::{WheelStats, WheelSummary, WheelTrace, MAX_WHEEL_POINTS};
