//! What a closed-loop run reports: per-tick metrics, the summary, the
//! trajectory CSV, the pointing plot, and the determinism digest.

mod digest;
mod metrics;
mod summary;
mod trajectory;

pub use digest::digest_records;
pub use metrics::{tick_metrics, TickMetrics};
pub use summary::{MpcSummary, RunSummary, SolveTimes};
pub use trajectory::{pointing_plot, trajectory_rows, TrajectoryRow};
