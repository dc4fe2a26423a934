//! The loop every node runs: receive, handle, publish, until the stop tick.

use super::STOP_TICK;
use crate::transport::{monotonic_ns, Publisher, Stamped, Subscriber, TransportError};
use std::time::Duration;

/// Why a node stopped abnormally.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// The transport failed.
    #[error(transparent)]
    Transport(#[from] TransportError),
    /// The node's component failed.
    #[error("{node}: {message}")]
    Component {
        /// Which node.
        node: &'static str,
        /// What failed.
        message: String,
    },
    /// Nothing arrived for too long.
    #[error("{node}: no input for {seconds} s (is the scheduler alive?)")]
    Silent {
        /// Which node.
        node: &'static str,
        /// How long it waited.
        seconds: u64,
    },
}

/// Message types that carry a tick.
pub trait Ticked: Copy {
    /// The tick.
    fn tick(&self) -> u64;
    /// A stop message.
    fn stop() -> Self;
}

macro_rules! ticked {
    ($t:ty) => {
        impl Ticked for $t {
            fn tick(&self) -> u64 {
                self.tick
            }
            fn stop() -> Self {
                Self { tick: STOP_TICK, ..Default::default() }
            }
        }
    };
}
ticked!(finepoint_msgs::SensorSample);
ticked!(finepoint_msgs::Estimate);
ticked!(finepoint_msgs::Command);

/// Run a node: each input is handled and its output published to every
/// publisher; a stop input is forwarded and ends the loop.
pub fn run_node<I, O, S, P, F, E>(
    name: &'static str,
    sub: &mut S,
    pubs: &mut [P],
    idle_limit: Duration,
    mut handle: F,
) -> Result<u64, NodeError>
where
    I: Ticked,
    O: Ticked + Stamped,
    S: Subscriber<I>,
    P: Publisher<O>,
    F: FnMut(&I) -> Result<O, E>,
    E: std::fmt::Display,
{
    let mut handled = 0;
    loop {
        let received = sub.receive(idle_limit)?;
        let rx_ns = monotonic_ns();
        let Some(msg) = received else {
            return Err(NodeError::Silent { node: name, seconds: idle_limit.as_secs() });
        };
        if msg.tick() == STOP_TICK {
            for p in pubs.iter_mut() {
                p.publish(&O::stop())?;
            }
            return Ok(handled);
        }
        let mut out = handle(&msg).map_err(|e| NodeError::Component { node: name, message: e.to_string() })?;
        out.set_input_received(rx_ns);
        for p in pubs.iter_mut() {
            p.publish(&out)?;
        }
        handled += 1;
    }
}
