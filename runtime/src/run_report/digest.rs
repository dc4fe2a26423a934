//! The determinism digest: SHA-256 over every message's deterministic bytes
//! (timing stamps excluded), in order — sensors, estimate, command per tick.

use crate::record::Log;
use crate::scheduler::TickRecord;
use finepoint_msgs::{Command, Deterministic, Estimate, SensorSample};
use sha2::{Digest, Sha256};

fn digest<'a>(ticks: impl Iterator<Item = (&'a SensorSample, &'a Estimate, &'a Command)>) -> String {
    let mut h = Sha256::new();
    let mut buf = Vec::with_capacity(4096);
    for (s, e, c) in ticks {
        buf.clear();
        s.write_deterministic(&mut buf);
        e.write_deterministic(&mut buf);
        c.write_deterministic(&mut buf);
        h.update(&buf);
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// Hex SHA-256 of a run's message payloads.
pub fn digest_records(records: &[TickRecord]) -> String {
    digest(records.iter().map(|r| (&r.sample, &r.estimate, &r.command)))
}

/// The same digest recomputed from a log.
pub fn digest_log(log: &Log) -> String {
    digest(log.ticks.iter().map(|t| (&t.sample, &t.estimate, &t.command)))
}
