//! finepoint-msgs: the wire contract between the scheduler, the estimator
//! and the controller — `#[repr(C)]`, `Copy`, fixed-size messages that
//! iceoryx2 can move through shared memory without serialisation. They are
//! also `bytemuck::Pod` (no padding, every bit pattern valid), which is how
//! the record log stores them byte for byte.
//!
//! Every message carries its `tick` and simulation time `t_ns`, and
//! wall-clock monotonic stamps taken at publish. The stamps are timing,
//! never behaviour: [`Deterministic::write_deterministic`] writes every field
//! *except* them, and that is what determinism digests and replay compare.
//!
//! ```
//! use finepoint_msgs::{Command, Deterministic};
//! let mut a = Command::default();
//! a.tick = 7;
//! a.torque_b_nm = [1e-6, 0.0, -2e-6];
//! let mut b = a;
//! b.publish_mono_ns = 123_456; // timing differs ...
//! b.solve_ns = 999;
//! let (mut ba, mut bb) = (Vec::new(), Vec::new());
//! a.write_deterministic(&mut ba);
//! b.write_deterministic(&mut bb);
//! assert_eq!(ba, bb); // ... behaviour does not.
//! ```

#![warn(missing_docs)]

mod command;
mod deterministic;
mod estimate;
mod hello;
mod hello_reply;
pub mod layout;
mod sensor_sample;
mod wire;

pub use command::{status, Command};
pub use deterministic::{Deterministic, FieldKind, FieldSpec};
pub use estimate::{rejected, Estimate};
pub use hello::{command_mode, role, Hello, TypeOffer, CONTRACT_VERSION, HELLO_MAGIC, TYPE_NAME_BYTES};
pub use hello_reply::{actuator, HelloReply, MAX_WHEELS, REASON_BYTES, REPLY_MAGIC};
pub use layout::{layout_hash, WireField, WireLayout, WireScalar, WireType};
pub use sensor_sample::SensorSample;

/// Number of error states of the estimator (δθ, δω, δb, δτ, δτ̇).
pub const ERROR_STATES: usize = 15;
