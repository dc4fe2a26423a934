//! Record and replay: one versioned binary log per run, holding the
//! resolved scenario and seeds in its header and every message of every
//! channel as framed, checksummed records, written as the run goes.
//!
//! Layout (little-endian):
//!
//! ```text
//! header : magic "FPLOG\0\r\n" | version u32 | len u32 | JSON (len bytes) | crc32 u32
//! record : channel u8 | tick u64 | len u32 | payload (len bytes) | crc32 u32
//! trailer: 0xFF | ticks u64 | 56 u32 | Trailer (56 bytes) | crc32 u32
//! ```
//!
//! Payloads are the `#[repr(C)]` messages byte for byte (timing stamps
//! included; comparisons use only their deterministic fields). Each tick
//! writes sensors, estimate, command, then applied (the torque the actuator
//! produced, the plant step at which the command took effect, and whether
//! the command or estimate missed its deadline). Version 2 added the switch
//! step and the actuator's command report in the sensor sample; version 5
//! the trailer, written when the run ends (completed, failed or
//! interrupted): a log without it is reported as truncated.

mod diff;
mod export;
mod fields;
mod format;
mod reader;
mod replay;
mod rerun;
mod writer;

pub use diff::{first_difference, DiffSummary, Difference, Extreme};
pub use export::export_csv;
pub use fields::{applied_columns, field_values, Exported, FieldValue};
pub use format::{Applied, Channel, LogEnd, LogHeader, Trailer, FORMAT_VERSION, MAGIC, TRAILER_CHANNEL};
pub use reader::{parse_log_prefix, read_log, read_log_prefix, Log, LogError, LoggedTick};
pub use replay::{replay, replay_with_stop, ReplayError, ReplayReport};
pub use rerun::{PlantRerun, RerunTick};
pub use writer::{applied_of, partial_path, LogWriter};
