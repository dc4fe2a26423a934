//! misses.csv (paced runs): one row per late or missed tick with where its
//! time went ([`super::blame`]), so that every miss and late-solve
//! fallback of a run keeps its reason.

use super::blame::{MissClass, TickBlame};
use super::metrics::TickMetrics;
use crate::output::{CsvStream, OutputDir, OutputError};
use crate::scheduler::TickRecord;
use serde::Serialize;
use std::path::PathBuf;

/// One row of misses.csv.
#[derive(Debug, Clone, Serialize)]
pub struct MissRow {
    /// Tick.
    pub tick: u64,
    /// Simulation time, s.
    pub t_s: f64,
    /// "late_solve", "missed_late" or "missed_never".
    pub class: MissClass,
    /// The scheduler's release lateness, µs.
    pub release_us: f64,
    /// Release → the estimator's receipt, less the queueing, µs.
    pub sample_hop_us: f64,
    /// The sample's wait behind the estimator's previous tick, µs.
    pub estimator_queue_us: f64,
    /// The estimator's receipt → publish, µs.
    pub estimator_compute_us: f64,
    /// The estimate's publish → the controller's receipt, less the queueing, µs.
    pub estimate_hop_us: f64,
    /// The estimate's wait behind the controller's previous tick, µs.
    pub controller_queue_us: f64,
    /// The controller's receipt → publish, µs.
    pub controller_compute_us: f64,
    /// The command's publish → its arrival at the scheduler, µs.
    pub command_hop_us: f64,
    /// How far past its deadline the command arrived (0 unless it missed and came), µs.
    pub past_deadline_us: f64,
    /// The largest cause: "release", "transport" (the three hops),
    /// "estimator" (its queue and compute) or "controller" (the same).
    pub dominant: super::blame::Cause,
}

/// The columns, in order (the header of a file without rows).
pub const MISSES_COLUMNS: [&str; 13] = [
    "tick",
    "t_s",
    "class",
    "release_us",
    "sample_hop_us",
    "estimator_queue_us",
    "estimator_compute_us",
    "estimate_hop_us",
    "controller_queue_us",
    "controller_compute_us",
    "command_hop_us",
    "past_deadline_us",
    "dominant",
];

impl MissRow {
    /// The row of tick `r` with blame `b`.
    pub fn new(r: &TickRecord, b: &TickBlame) -> Self {
        let us = |ns: u64| ns as f64 / 1e3;
        let s = &b.spans;
        Self {
            tick: r.sample.tick,
            t_s: r.sample.t_ns as f64 * 1e-9,
            class: b.class,
            release_us: us(s.release),
            sample_hop_us: us(s.sample_hop),
            estimator_queue_us: us(s.estimator_queue),
            estimator_compute_us: us(s.estimator_compute),
            estimate_hop_us: us(s.estimate_hop),
            controller_queue_us: us(s.controller_queue),
            controller_compute_us: us(s.controller_compute),
            command_hop_us: us(s.command_hop),
            past_deadline_us: us(b.past_deadline_ns),
            dominant: b.dominant(),
        }
    }
}

/// misses.csv written as the run goes.
pub struct MissesWriter(CsvStream);

impl MissesWriter {
    /// Start misses.csv in `out`.
    pub fn create(out: &OutputDir) -> Result<Self, OutputError> {
        Ok(Self(out.stream_csv("misses.csv")?))
    }

    /// Write tick `r`'s row when it was late or missed.
    pub fn push(&mut self, r: &TickRecord, m: &TickMetrics) -> Result<(), OutputError> {
        match &m.blame {
            Some(b) => self.0.row(&MissRow::new(r, b)),
            None => Ok(()),
        }
    }

    /// Finish misses.csv (renamed into place).
    pub fn finish(mut self) -> Result<PathBuf, OutputError> {
        self.0.header_if_empty(&MISSES_COLUMNS)?;
        self.0.finish()
    }
}
