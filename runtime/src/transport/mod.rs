//! Transports carry messages between nodes. A publisher stamps the
//! monotonic clock into the message at publish; a subscriber waits for the
//! next message up to a timeout. Implementations: in-process (crossbeam's `ArrayQueue`, preallocated,
//! and a condition variable, `inproc.rs`) and iceoryx2 (shared memory).
//!
//! What is copied where: [`Publisher::publish`] copies the caller's message
//! once, into the transport's buffer (iceoryx2: the loaned shared-memory
//! sample; in-process: the channel slot); [`Publisher::publish_with`] builds
//! the message in that buffer (iceoryx2: with no copy at all; in-process: on the
//! stack, then moved into the slot). [`Subscriber::receive`]
//! copies the message out (the scheduler keeps every tick's messages in its
//! record); [`Subscriber::receive_in_place`] hands the received message to a
//! closure where it lies (iceoryx2: in shared memory), which is how the nodes
//! compute from it.

pub mod inproc;
pub mod ipc;
mod ipc_config;
mod ipc_services;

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
    /// Publish one message: `msg` is copied once, into the transport's buffer.
    fn publish(&mut self, msg: &T) -> Result<(), TransportError>;

    /// Publish one message built in place: `fill` gets the transport's own
    /// buffer (iceoryx2: the loaned shared-memory sample), all-zero, and
    /// writes the message into it; the publish stamp is set after `fill`.
    /// When `fill` returns false nothing is sent (the loan is given back).
    /// The default builds it on the stack and hands it to [`Self::publish`]
    /// (the in-process channel moves messages by value anyway).
    fn publish_with(&mut self, fill: &mut dyn FnMut(&mut T) -> bool) -> Result<(), TransportError>
    where
        T: bytemuck::Zeroable,
    {
        let mut m = T::zeroed();
        match fill(&mut m) {
            true => self.publish(&m),
            false => Ok(()),
        }
    }
}

/// Receives messages of type `T`.
pub trait Subscriber<T> {
    /// The next message (a copy), or `None` after `timeout` with nothing.
    fn receive(&mut self, timeout: Duration) -> Result<Option<T>, TransportError>;

    /// Wait for the next message up to `timeout` and hand it to `f` where it
    /// lies (iceoryx2: in the shared-memory sample, released after `f`
    /// returns); `None` after `timeout` with nothing. The default copies it
    /// out first (the in-process channel moves messages by value anyway).
    fn receive_in_place<R>(&mut self, timeout: Duration, f: impl FnOnce(&T) -> R) -> Result<Option<R>, TransportError>
    where
        Self: Sized,
    {
        Ok(self.receive(timeout)?.map(|m| f(&m)))
    }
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
