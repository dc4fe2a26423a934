//! MCAP export of a run (`run --mcap OUT.mcap`) or a recorded log
//! (`log FILE.fplog --mcap OUT.mcap`), for Foxglove and other MCAP
//! readers: one channel per wire channel (sensors, estimate, command,
//! applied), the plant's truth (attitude as a `foxglove.PoseInFrame`;
//! rate, disturbance and pointing errors) and the per-tick latency split.
//! Every channel has a JSON Schema and JSON messages; log time is the
//! simulated time t_k (ns), publish time the message's CLOCK_MONOTONIC
//! publish stamp; scenario and seed are metadata records; chunks are
//! LZ4-compressed. A log does not hold the truth: its export re-runs the
//! plant from the recorded seeds and commands (as `replay --full` does)
//! and writes the truth only when that reproduces every recorded sensor
//! sample bit for bit. docs/mcap.md says exactly what is written.
//!
//! ```no_run
//! use finepoint_runtime::mcap_export::export_log;
//! use finepoint_runtime::record::read_log;
//! let log = read_log("run.fplog".as_ref()).unwrap();
//! let done = export_log(&log, "run.fplog", "run.mcap".as_ref()).unwrap();
//! println!("{} messages, truth: {}", done.messages, done.truth_mismatch.is_none());
//! ```

mod from_log;
mod messages;
mod schema;
mod writer;

pub use from_log::{export_log, LogExport, LogExportError};
pub use messages::INERTIAL_FRAME_ID;
pub use writer::{McapExportError, McapRunInfo, McapWriter, CHUNK_BYTES};

/// The channels' topics, in the order they are written each tick.
pub mod topics {
    /// SensorSample (`finepoint.SensorSample`).
    pub const SENSORS: &str = "/sensors";
    /// Estimate (`finepoint.Estimate`).
    pub const ESTIMATE: &str = "/estimate";
    /// Command (`finepoint.Command`).
    pub const COMMAND: &str = "/command";
    /// What the actuator applied (`finepoint.Applied`).
    pub const APPLIED: &str = "/applied";
    /// True attitude (`foxglove.PoseInFrame`).
    pub const TRUTH_ATTITUDE: &str = "/truth/attitude";
    /// True rate, disturbance and pointing errors (`finepoint.TruthPointing`).
    pub const TRUTH_POINTING: &str = "/truth/pointing";
    /// Latency split (`finepoint.LatencySplit`).
    pub const LATENCY: &str = "/latency";
    /// Every topic, in the order written.
    pub const ALL: [&str; 7] = [SENSORS, ESTIMATE, COMMAND, APPLIED, TRUTH_ATTITUDE, TRUTH_POINTING, LATENCY];

    /// Whether `topic` is one of the truth channels (absent when a log's
    /// plant cannot be reproduced).
    pub fn is_truth(topic: &str) -> bool {
        topic.starts_with("/truth/")
    }
}
