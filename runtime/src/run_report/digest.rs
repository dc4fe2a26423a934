//! The determinism digest: SHA-256 over every message's deterministic bytes
//! (timing stamps excluded), in order — sensors, estimate, command per tick.

use crate::record::Log;
use finepoint_msgs::{Command, Deterministic, Estimate, SensorSample};
use sha2::{Digest, Sha256};

/// The digest built one tick at a time (a run streams its ticks through it).
#[derive(Clone)]
pub struct Digester {
    hash: Sha256,
    buf: Vec<u8>,
}

impl Default for Digester {
    fn default() -> Self {
        Self { hash: Sha256::new(), buf: Vec::with_capacity(4096) }
    }
}

impl Digester {
    /// Add one tick's three messages.
    pub fn push(&mut self, s: &SensorSample, e: &Estimate, c: &Command) {
        self.buf.clear();
        s.write_deterministic(&mut self.buf);
        e.write_deterministic(&mut self.buf);
        c.write_deterministic(&mut self.buf);
        self.hash.update(&self.buf);
    }

    /// Hex SHA-256 of the ticks so far.
    pub fn hex(&self) -> String {
        self.hash.clone().finalize().iter().map(|b| format!("{b:02x}")).collect()
    }
}

/// The same digest recomputed from a log.
pub fn digest_log(log: &Log) -> String {
    let mut d = Digester::default();
    log.ticks.iter().for_each(|t| d.push(&t.sample, &t.estimate, &t.command));
    d.hex()
}
