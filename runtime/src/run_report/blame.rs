//! Where the time of a late or missed tick went, from its stamps.
//!
//! A tick's messages form a chain: the scheduled release, the release (the
//! sample's publish), the estimator's receipt and publish, the controller's
//! receipt and publish, the command's arrival. Each span between two stamps
//! goes to one cause:
//!
//! * **release** — scheduled release → release: the scheduler's own lateness;
//! * **estimator** — receipt → publish of the estimate, and the part of the
//!   sample's hop spent queued behind the estimator's previous tick (the
//!   sample was there before the estimator had published that one);
//! * **controller** — the same for the controller (its compute, and the
//!   estimate's wait behind its previous tick);
//! * **transport** — the rest of the three hops.
//!
//! A message that never arrived leaves its stamps out: the time from the last
//! known stamp to the deadline goes to the node that owed the next one (the
//! estimator when no estimate came, else the controller). The dominant cause
//! is the largest span (ties: the earlier in the chain). Classes: a
//! late-solve fallback (the command came in time, the solve ran out of its
//! budget: the chain up to the command's publish), a miss whose command came
//! late (up to its arrival), and a miss whose command never came (up to the
//! deadline).

use crate::scheduler::TickRecord;
use finepoint_msgs::status;
use serde::Serialize;

/// What a late or missed tick's time went to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cause {
    /// The scheduler released the tick late.
    Release,
    /// Hops between the processes.
    Transport,
    /// The estimator's compute (and its backlog).
    Estimator,
    /// The controller's compute (and its backlog).
    Controller,
}

/// The causes in chain order.
pub const CAUSES: [Cause; 4] = [Cause::Release, Cause::Transport, Cause::Estimator, Cause::Controller];

impl Cause {
    /// In words, for the text summary.
    pub fn words(self) -> &'static str {
        match self {
            Cause::Release => "scheduler release lateness",
            Cause::Transport => "transport",
            Cause::Estimator => "estimator compute",
            Cause::Controller => "controller compute",
        }
    }
}

/// The kind of late tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MissClass {
    /// The command came in time, but its solve reached its budget (status 6).
    LateSolve,
    /// The command missed its deadline and arrived later.
    MissedLate,
    /// The command missed its deadline and never arrived.
    MissedNever,
}

/// The spans of one late or missed tick, ns, in chain order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Spans {
    /// Scheduled release → release.
    pub release: u64,
    /// Release → the estimator's receipt, less `estimator_queue`.
    pub sample_hop: u64,
    /// The sample's wait behind the estimator's previous tick.
    pub estimator_queue: u64,
    /// The estimator's receipt → its publish.
    pub estimator_compute: u64,
    /// The estimate's publish → the controller's receipt, less `controller_queue`.
    pub estimate_hop: u64,
    /// The estimate's wait behind the controller's previous tick.
    pub controller_queue: u64,
    /// The controller's receipt → its publish.
    pub controller_compute: u64,
    /// The command's publish → its arrival at the scheduler.
    pub command_hop: u64,
}

/// The split of one late or missed tick's time, ns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TickBlame {
    /// Which kind of late tick.
    pub class: MissClass,
    /// The spans.
    pub spans: Spans,
    /// Per cause, in [`CAUSES`] order: the spans summed by cause.
    pub ns: [u64; 4],
    /// How far past its deadline the command arrived (0 unless it missed and came), ns.
    pub past_deadline_ns: u64,
}

impl TickBlame {
    /// The largest cause.
    pub fn dominant(&self) -> Cause {
        let mut best = 0;
        for i in 1..4 {
            if self.ns[i] > self.ns[best] {
                best = i;
            }
        }
        CAUSES[best]
    }
}

/// Splits ticks in order, remembering the nodes' previous publish stamps
/// (for the backlog behind them).
#[derive(Debug, Clone, Copy, Default)]
pub struct Blamer {
    prev_estimate_publish_ns: u64,
    prev_command_publish_ns: u64,
}

/// `later − earlier` when both stamps are known and in order, else 0.
fn span(earlier: u64, later: u64) -> u64 {
    if earlier > 0 && later > 0 {
        later.saturating_sub(earlier)
    } else {
        0
    }
}

impl Blamer {
    /// The split of tick `r` when it was late or missed (None otherwise,
    /// and in lockstep); every tick must pass through, in order.
    pub fn split(&mut self, r: &TickRecord) -> Option<TickBlame> {
        let (t, e, c) = (&r.timing, &r.estimate, &r.command);
        let estimate_real = !t.estimate_missing || t.estimate_late;
        let (e_in, e_out) = if estimate_real { (e.received_mono_ns, e.publish_mono_ns) } else { (0, 0) };
        let (c_in, c_out, arrival) = match (t.missed, t.late_command_received_mono_ns) {
            (false, _) => (c.received_mono_ns, c.publish_mono_ns, t.command_received_mono_ns),
            (true, 0) => (0, 0, 0),
            (true, at) => (t.late_command_input_mono_ns, at, at),
        };
        let (prev_e, prev_c) = (self.prev_estimate_publish_ns, self.prev_command_publish_ns);
        if e_out > 0 {
            self.prev_estimate_publish_ns = e_out;
        }
        if c_out > 0 {
            self.prev_command_publish_ns = c_out;
        }
        let class = match (t.missed, arrival) {
            _ if t.deadline_mono_ns == 0 => return None,
            (false, _) if c.status == status::LATE_FALLBACK => MissClass::LateSolve,
            (false, _) => return None,
            (true, 0) => MissClass::MissedNever,
            (true, _) => MissClass::MissedLate,
        };
        let release = r.sample.publish_mono_ns;
        // A hop [from, to] into a node that was still busy until `busy`:
        // (the wait behind the node, the rest).
        let hop = |from: u64, to: u64, busy: u64| {
            let queued = span(from, busy.min(to));
            (queued, span(from, to) - queued)
        };
        let (estimator_queue, sample_hop) = hop(release, e_in, prev_e);
        let (controller_queue, estimate_hop) = hop(e_out, c_in, prev_c);
        let mut s = Spans {
            release: t.release_jitter_ns,
            sample_hop,
            estimator_queue,
            estimator_compute: span(e_in, e_out),
            estimate_hop,
            controller_queue,
            controller_compute: span(c_in, c_out),
            command_hop: if class == MissClass::LateSolve { 0 } else { span(c_out, arrival) },
        };
        if class == MissClass::MissedNever {
            // The node that owed the next stamp, from the last one to the deadline.
            match e_out {
                0 => s.estimator_compute += span(release, t.deadline_mono_ns),
                _ => s.controller_compute += span(e_out, t.deadline_mono_ns),
            }
        }
        let ns = [
            s.release,
            s.sample_hop + s.estimate_hop + s.command_hop,
            s.estimator_queue + s.estimator_compute,
            s.controller_queue + s.controller_compute,
        ];
        Some(TickBlame { class, spans: s, ns, past_deadline_ns: span(t.deadline_mono_ns, arrival) })
    }
}
