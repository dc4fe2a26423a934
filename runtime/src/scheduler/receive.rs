//! Waiting for a peer's message: in slices of at most 100 ms, so that a
//! stop flag, a dead child and a silent peer are all noticed promptly.

use super::RunError;
use crate::nodes::Ticked;
use crate::transport::{monotonic_ns, Stamped, Subscriber};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// The longest single receive before the flag and the peers are looked at again.
pub const RECEIVE_SLICE: Duration = Duration::from_millis(100);

/// What the scheduler looks at while it waits.
pub struct Watch<'a> {
    /// Err when a peer is known dead.
    pub liveness: &'a mut dyn FnMut() -> Result<(), RunError>,
    /// Set by a signal handler to stop the run.
    pub stop: Option<&'a AtomicBool>,
    /// How long a peer may stay silent (no deadline) before the run fails.
    pub peer_timeout: Duration,
}

impl Watch<'_> {
    /// Whether a stop was asked.
    pub fn stopped(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }

    /// Err if a stop was asked (at `tick`) or a peer died.
    pub fn check(&mut self, tick: u64) -> Result<(), RunError> {
        if self.stopped() {
            return Err(RunError::Interrupted { tick });
        }
        (self.liveness)()
    }
}

/// Receive the message for `tick` before `deadline_ns` (None: wait up to
/// the peer timeout). What is already waiting is always taken, also once
/// the deadline has passed (one last look, without waiting); the caller
/// judges it by its stamps. Answers to earlier ticks are discarded, after
/// being pushed to `late` when given (a late command or estimate).
pub fn receive_for<T: Ticked + Stamped, S: Subscriber<T> + ?Sized>(
    sub: &mut S,
    channel: &'static str,
    tick: u64,
    deadline_ns: Option<u64>,
    watch: &mut Watch<'_>,
    mut late: Option<&mut Vec<T>>,
) -> Result<Option<T>, RunError> {
    let silent_since = monotonic_ns();
    let timeout_ns = watch.peer_timeout.as_nanos() as u64;
    loop {
        let now = monotonic_ns();
        let passed = deadline_ns.is_some_and(|d| now >= d);
        let slice = match deadline_ns {
            Some(d) if !passed => Duration::from_nanos(d - now).min(RECEIVE_SLICE),
            Some(_) => Duration::ZERO,
            None => RECEIVE_SLICE,
        };
        match sub.receive(slice)? {
            Some(m) if m.tick() == tick => return Ok(Some(m)),
            Some(m) if m.tick() < tick => {
                if let Some(l) = late.as_deref_mut() {
                    l.push(m);
                }
            }
            Some(m) => return Err(RunError::OutOfStep { channel, expected: tick, got: m.tick() }),
            None if passed => return Ok(None),
            None => {
                watch.check(tick)?;
                if deadline_ns.is_none() && monotonic_ns().saturating_sub(silent_since) > timeout_ns {
                    return Err(RunError::Silent { peer: channel, seconds: watch.peer_timeout.as_secs_f64(), tick });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transport::{inproc, Publisher};
    use finepoint_msgs::Estimate;

    #[test]
    fn what_is_waiting_is_taken_even_after_the_deadline_and_earlier_ticks_go_to_late() {
        let (mut tx, mut rx) = inproc::channel::<Estimate>("estimate");
        for tick in [3, 4] {
            tx.publish(&Estimate { tick, ..Default::default() }).unwrap();
        }
        let mut alive = || Ok(());
        let mut watch = Watch { liveness: &mut alive, stop: None, peer_timeout: Duration::from_secs(1) };
        let mut late = Vec::new();
        // The deadline passed long ago: one last look still finds tick 4.
        let got = receive_for(&mut rx, "estimate", 4, Some(1), &mut watch, Some(&mut late)).unwrap();
        assert_eq!(got.map(|e| e.tick), Some(4));
        assert_eq!(late.iter().map(|e| e.tick).collect::<Vec<_>>(), [3]);
        // Nothing waiting: past the deadline it returns at once, empty.
        assert!(receive_for(&mut rx, "estimate", 5, Some(1), &mut watch, None).unwrap().is_none());
    }
}
