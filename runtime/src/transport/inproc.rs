//! In-process transport: threads over crossbeam channels.

use super::{monotonic_ns, Publisher, Stamped, Subscriber, TransportError};
use crossbeam::channel::{unbounded, Receiver, RecvTimeoutError, Sender};
use std::time::Duration;

/// Sending half.
pub struct InprocPublisher<T> {
    name: &'static str,
    tx: Sender<T>,
}

/// Receiving half.
pub struct InprocSubscriber<T> {
    name: &'static str,
    rx: Receiver<T>,
}

/// A named channel.
pub fn channel<T>(name: &'static str) -> (InprocPublisher<T>, InprocSubscriber<T>) {
    let (tx, rx) = unbounded();
    (InprocPublisher { name, tx }, InprocSubscriber { name, rx })
}

impl<T: Copy + Stamped> Publisher<T> for InprocPublisher<T> {
    fn publish(&mut self, msg: &T) -> Result<(), TransportError> {
        let mut m = *msg;
        m.stamp(monotonic_ns());
        self.tx.send(m).map_err(|_| TransportError::Disconnected(self.name))
    }
}

impl<T> Subscriber<T> for InprocSubscriber<T> {
    fn receive(&mut self, timeout: Duration) -> Result<Option<T>, TransportError> {
        match self.rx.recv_timeout(timeout) {
            Ok(m) => Ok(Some(m)),
            Err(RecvTimeoutError::Timeout) => Ok(None),
            Err(RecvTimeoutError::Disconnected) => Err(TransportError::Disconnected(self.name)),
        }
    }
}
