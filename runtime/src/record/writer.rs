//! Writing a log as the run goes: buffered, ended by a trailer (tick count,
//! SHA-256 of the records, how the run ended), flushed and renamed into
//! place at the end. Until then the records go to `FILE.partial`, which
//! after a crash holds a readable prefix without a trailer — and an
//! existing FILE is never clobbered by a run that did not finish.

use super::format::{Applied, Channel, LogEnd, LogHeader, Trailer, FORMAT_VERSION, FRAME_HEAD_BYTES, MAGIC, TRAILER_CHANNEL};
use crate::scheduler::TickRecord;
use sha2::{Digest, Sha256};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The applied record of a finished tick: the torque produced, the
/// missed-deadline flags and the switch step.
pub fn applied_of(r: &TickRecord) -> Applied {
    let mut flags = 0;
    if r.timing.missed {
        flags |= Applied::COMMAND_MISSED;
    }
    if r.timing.estimate_missing {
        flags |= Applied::ESTIMATE_MISSING;
    }
    Applied { torque_b_nm: r.applied_b_nm.into(), flags, switch_steps: r.interval.switch_steps }
}

/// Where a file is written until it is complete: `FILE.partial`.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut partial = path.as_os_str().to_owned();
    partial.push(".partial");
    PathBuf::from(partial)
}

/// An open log.
pub struct LogWriter {
    out: BufWriter<File>,
    partial: PathBuf,
    path: PathBuf,
    records: u64,
    finished: bool,
    /// SHA-256 of every record so far, for the trailer.
    digest: Sha256,
}

/// A log dropped before [`LogWriter::finish`] with no record written (the
/// run was refused or its nodes never came up) removes its `.partial`:
/// there is no prefix to keep. One with records keeps it (and a crash
/// never runs this).
impl Drop for LogWriter {
    fn drop(&mut self) {
        if !self.finished && self.records == 0 {
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}

impl LogWriter {
    /// Start a log at `path` with `header`; a directory at `path` is
    /// refused here, before any record (the rename at the end would fail).
    pub fn create(path: &Path, header: &LogHeader) -> std::io::Result<Self> {
        if path.is_dir() {
            let why = "it is a directory: give the log's file name, e.g. DIR/run.fplog";
            return Err(std::io::Error::new(std::io::ErrorKind::IsADirectory, why));
        }
        let partial = partial_path(path);
        let mut out = BufWriter::new(File::create(&partial)?);
        let json = serde_json::to_vec(header).expect("the header serialises");
        out.write_all(&MAGIC)?;
        out.write_all(&FORMAT_VERSION.to_le_bytes())?;
        out.write_all(&(json.len() as u32).to_le_bytes())?;
        out.write_all(&json)?;
        out.write_all(&crc32fast::hash(&json).to_le_bytes())?;
        Ok(Self { out, partial, path: path.to_path_buf(), records: 0, finished: false, digest: Sha256::new() })
    }

    /// One record: channel, tick, payload length, payload, then the CRC-32
    /// of everything before it. The frame head is built on the stack and the
    /// CRC computed incrementally, so a record allocates nothing (the
    /// BufWriter's buffer is allocated once, in `create`).
    fn record(&mut self, channel: Channel, tick: u64, payload: &[u8]) -> std::io::Result<()> {
        self.frame(channel as u8, tick, payload)?;
        self.records += 1;
        Ok(())
    }

    /// One frame (a record or the trailer), hashed into the digest.
    fn frame(&mut self, channel: u8, tick: u64, payload: &[u8]) -> std::io::Result<()> {
        let mut head = [0u8; FRAME_HEAD_BYTES];
        head[0] = channel;
        head[1..9].copy_from_slice(&tick.to_le_bytes());
        head[9..13].copy_from_slice(&(payload.len() as u32).to_le_bytes());
        let mut crc = crc32fast::Hasher::new();
        crc.update(&head);
        crc.update(payload);
        let crc = crc.finalize().to_le_bytes();
        for part in [&head[..], payload, &crc] {
            self.digest.update(part);
            self.out.write_all(part)?;
        }
        Ok(())
    }

    /// Append one tick's four records.
    pub fn write_tick(&mut self, r: &TickRecord) -> std::io::Result<()> {
        let k = r.sample.tick;
        self.record(Channel::Sensors, k, bytemuck::bytes_of(&r.sample))?;
        self.record(Channel::Estimate, k, bytemuck::bytes_of(&r.estimate))?;
        self.record(Channel::Command, k, bytemuck::bytes_of(&r.command))?;
        self.record(Channel::Applied, k, bytemuck::bytes_of(&applied_of(r)))
    }

    /// Records written so far.
    pub fn records(&self) -> u64 {
        self.records
    }

    /// Write the trailer (tick count, digest, how the run ended), flush,
    /// sync and move the log into place; returns its path.
    pub fn finish(mut self, end: LogEnd) -> std::io::Result<PathBuf> {
        let ticks = self.records / 4;
        let digest = self.digest.clone().finalize().into();
        let trailer = Trailer { ticks, records: self.records, digest, end: end as u32, reserved: 0 };
        self.frame(TRAILER_CHANNEL, ticks, bytemuck::bytes_of(&trailer))?;
        self.out.flush()?;
        self.out.get_ref().sync_all()?;
        std::fs::rename(&self.partial, &self.path)?;
        self.finished = true;
        Ok(self.path.clone())
    }
}
