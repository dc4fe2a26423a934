//! What a closed-loop run reports: per-tick metrics, the summary, the
//! trajectory CSV, the pointing plot, and the determinism digest.

mod digest;
mod latency;
mod metrics;
mod stats;
mod summary;
mod trajectory;

pub use digest::{digest_log, Digester};
pub use latency::{DeadlineSummary, Latency, Percentiles, HISTOGRAMS};
pub use metrics::{tick_metrics, TickMetrics};
pub use stats::{Counts, FiniteMean, Rms, RunStats, Window};
pub use summary::{FlightModelSummary, InertiaSummary, MpcSummary, Processes, Rejected, RunSummary, SolveTimes, SETTLE_S};
pub use trajectory::{PointingTrace, TrajectoryRow, TrajectoryWriter};
