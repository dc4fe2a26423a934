//! The determinism digest: SHA-256 over every message's deterministic bytes
//! (timing stamps excluded), in order — sensors, estimate, command per tick.

use crate::scheduler::TickRecord;
use finepoint_msgs::Deterministic;
use sha2::{Digest, Sha256};

/// Hex SHA-256 of the run's message payloads.
pub fn digest_records(records: &[TickRecord]) -> String {
    let mut h = Sha256::new();
    let mut buf = Vec::with_capacity(4096);
    for r in records {
        buf.clear();
        r.sample.write_deterministic(&mut buf);
        r.estimate.write_deterministic(&mut buf);
        r.command.write_deterministic(&mut buf);
        h.update(&buf);
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}
