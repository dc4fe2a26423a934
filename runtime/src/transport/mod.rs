//! Transports carry messages between nodes. A publisher stamps the
//! monotonic clock into the message at publish; a subscriber waits for the
//! next message up to a timeout. Implementations: in-process (crossbeam) and iceoryx2 (shared memory).

pub mod inproc;
pub mod ipc;

use std::time::Duration;

/// Why a transport operation failed.
#[derive(Debug, thiserror::Error)]
pub enum TransportError {
    /// The other side has gone away.
    #[error("channel `{0}` disconnected (the peer stopped or crashed)")]
    Disconnected(&'static str),
    /// iceoryx2 refused an operation.
    #[error("iceoryx2: {0}")]
    Ipc(String),
}

/// Sends messages of type `T`.
pub trait Publisher<T> {
    /// Publish one message.
    fn publish(&mut self, msg: &T) -> Result<(), TransportError>;
}

/// Receives messages of type `T`.
pub trait Subscriber<T> {
    /// The next message, or `None` after `timeout` with nothing.
    fn receive(&mut self, timeout: Duration) -> Result<Option<T>, TransportError>;
}

/// Messages that carry a publish stamp.
pub trait Stamped {
    /// Set the monotonic publish stamp, ns.
    fn stamp(&mut self, mono_ns: u64);
    /// The monotonic publish stamp, ns.
    fn stamped_ns(&self) -> u64;
    /// Record when this message's input was received (no-op without an input).
    fn set_input_received(&mut self, _mono_ns: u64) {}
}

macro_rules! stamped {
    ($t:ty) => {
        impl Stamped for $t {
            fn stamp(&mut self, mono_ns: u64) {
                self.publish_mono_ns = mono_ns;
            }
            fn stamped_ns(&self) -> u64 {
                self.publish_mono_ns
            }
        }
    };
    ($t:ty, received) => {
        impl Stamped for $t {
            fn stamp(&mut self, mono_ns: u64) {
                self.publish_mono_ns = mono_ns;
            }
            fn stamped_ns(&self) -> u64 {
                self.publish_mono_ns
            }
            fn set_input_received(&mut self, mono_ns: u64) {
                self.received_mono_ns = mono_ns;
            }
        }
    };
}
stamped!(finepoint_msgs::SensorSample);
stamped!(finepoint_msgs::Estimate, received);
stamped!(finepoint_msgs::Command, received);

/// CLOCK_MONOTONIC in ns: one time base shared by every process of a run
/// (std's `Instant` cannot be sent between processes).
pub fn monotonic_ns() -> u64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime only writes the timespec we own; CLOCK_MONOTONIC always exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}
