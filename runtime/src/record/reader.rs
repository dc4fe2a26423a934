//! Reading a log, validating everything: magic, version, header checksum,
//! for each record its completeness, channel, length, checksum and order,
//! and the trailer that ends a finished log (its tick and record counts and
//! the SHA-256 of the records). Every error names the record and its byte
//! offset; nothing panics.

use super::format::{Applied, Channel, LogEnd, LogHeader, Trailer, FORMAT_VERSION, MAGIC, TRAILER_CHANNEL};
use finepoint_msgs::{Command, Estimate, SensorSample};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// Why a log could not be read.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// Not a finepoint log.
    #[error("not a finepoint log: the first 8 bytes are {found:02x?}, expected \"FPLOG\\0\\r\\n\"")]
    BadMagic {
        /// What was there.
        found: Vec<u8>,
    },
    /// Written by an incompatible version.
    #[error("log format version {found} is not supported (this build reads version {supported})")]
    UnknownVersion {
        /// The file's version.
        found: u32,
        /// This build's.
        supported: u32,
    },
    /// The header is damaged.
    #[error("header at byte offset {offset}: {reason}")]
    Header {
        /// Where.
        offset: u64,
        /// What is wrong.
        reason: String,
    },
    /// The log ends at a record boundary without its trailer.
    #[error("{}", truncated_text(*ticks))]
    Truncated {
        /// Complete ticks read.
        ticks: u64,
    },
    /// A record is damaged, misplaced or cut off.
    #[error("record {record} at byte offset {offset}: {reason}")]
    Record {
        /// Record index (0-based).
        record: u64,
        /// Byte offset of the record's start.
        offset: u64,
        /// What is wrong.
        reason: String,
    },
}

fn truncated_text(ticks: u64) -> String {
    let at = match ticks {
        0 => "truncated before its first tick".to_string(),
        n => format!("truncated after tick {}", n - 1),
    };
    format!(
        "{at}: the log ends without its trailer ({ticks} complete ticks); the run that wrote it was killed or the file was cut"
    )
}

/// The four records of one tick.
#[derive(Debug, Clone, Copy)]
pub struct LoggedTick {
    /// Tick.
    pub tick: u64,
    /// The sensor sample.
    pub sample: SensorSample,
    /// The estimate.
    pub estimate: Estimate,
    /// The command the scheduler used.
    pub command: Command,
    /// What was applied.
    pub applied: Applied,
}

/// A whole log.
#[derive(Debug, Clone)]
pub struct Log {
    /// The header.
    pub header: LogHeader,
    /// Every tick, in order.
    pub ticks: Vec<LoggedTick>,
    /// Records read.
    pub records: u64,
    /// How the run ended, as the trailer says (None: no trailer read).
    pub end: Option<LogEnd>,
}

struct Cursor<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let s = self.buf.get(self.pos..self.pos.checked_add(n)?)?;
        self.pos += n;
        Some(s)
    }
    fn u32(&mut self) -> Option<u32> {
        self.take(4).map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")))
    }
    fn u64(&mut self) -> Option<u64> {
        self.take(8).map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")))
    }
}

fn parse_header(c: &mut Cursor<'_>) -> Result<LogHeader, LogError> {
    let magic = c.take(8).ok_or_else(|| LogError::BadMagic { found: c.buf.to_vec() })?;
    if magic != MAGIC {
        return Err(LogError::BadMagic { found: magic.to_vec() });
    }
    let bad = |offset: usize, reason: &str| LogError::Header { offset: offset as u64, reason: reason.to_string() };
    let version = c.u32().ok_or_else(|| bad(8, "truncated before the version"))?;
    if version != FORMAT_VERSION {
        return Err(LogError::UnknownVersion { found: version, supported: FORMAT_VERSION });
    }
    let len = c.u32().ok_or_else(|| bad(12, "truncated before the header length"))? as usize;
    let json = c.take(len).ok_or_else(|| bad(16, "truncated inside the header"))?;
    let crc = c.u32().ok_or_else(|| bad(16 + len, "truncated before the header checksum"))?;
    if crc32fast::hash(json) != crc {
        return Err(bad(16, "header checksum mismatch (the header is corrupted)"));
    }
    let header: LogHeader = serde_json::from_slice(json).map_err(|e| bad(16, &format!("header is not valid: {e}")))?;
    header.check().map_err(|e| bad(16, &format!("header is not valid: {e}")))?;
    Ok(header)
}

/// Read as much of a log as is valid: the header, the complete ticks, and
/// the first error met (if any). Bad magic/version/header are errors outright.
pub fn read_log_prefix(path: &Path) -> Result<(Log, Option<LogError>), LogError> {
    let buf = std::fs::read(path).map_err(|source| LogError::Io { path: path.to_path_buf(), source })?;
    parse_log_prefix(&buf)
}

/// As [`read_log_prefix`], from the bytes of a log (the fuzz target's entry).
pub fn parse_log_prefix(buf: &[u8]) -> Result<(Log, Option<LogError>), LogError> {
    let mut c = Cursor { buf, pos: 0 };
    let header = parse_header(&mut c)?;
    let mut log = Log { header, ticks: Vec::new(), records: 0, end: None };
    let mut digest = Sha256::new();
    let order = [Channel::Sensors, Channel::Estimate, Channel::Command, Channel::Applied];
    let mut pending: Option<LoggedTick> = None;
    let mut index = 0u64;
    while c.pos < buf.len() {
        let start = c.pos;
        let fail = |reason: String| LogError::Record { record: index, offset: start as u64, reason };
        let (Some(ch), Some(tick), Some(len)) = (c.take(1).map(|b| b[0]), c.u64(), c.u32()) else {
            return Ok((log, Some(fail("truncated inside the record frame".into()))));
        };
        let Some(payload) = c.take(len as usize) else {
            return Ok((log, Some(fail(format!("truncated: {len} payload bytes announced, {} left", buf.len() - start - 13)))));
        };
        let Some(crc) = c.u32() else {
            return Ok((log, Some(fail("truncated before the checksum".into()))));
        };
        if crc32fast::hash(&buf[start..start + 13 + len as usize]) != crc {
            let what = Channel::from_u8(ch).map(|c| c.name()).unwrap_or("unknown-channel");
            return Ok((
                log,
                Some(fail(format!("checksum mismatch in the {what} record framed as tick {tick} (the record is corrupted)"))),
            ));
        }
        if ch == TRAILER_CHANNEL {
            let trailer = check_trailer(&log, pending.is_some(), payload, &digest, buf.len() - c.pos).map_err(fail);
            match trailer {
                Ok(end) => log.end = Some(end),
                Err(e) => return Ok((log, Some(e))),
            }
            return Ok((log, None));
        }
        digest.update(&buf[start..c.pos]);
        let Some(channel) = Channel::from_u8(ch) else {
            return Ok((log, Some(fail(format!("unknown channel {ch}")))));
        };
        if len as usize != channel.payload_len() {
            return Ok((
                log,
                Some(fail(format!("{} payload is {len} bytes, expected {}", channel.name(), channel.payload_len()))),
            ));
        }
        let expected = order[(index % 4) as usize];
        let expected_tick = index / 4;
        if channel != expected || tick != expected_tick {
            let msg = format!("found {} for tick {tick}, expected {} for tick {expected_tick}", channel.name(), expected.name());
            return Ok((log, Some(fail(msg))));
        }
        // The message's own tick must be its frame's (a crafted record
        // with an intact checksum would otherwise stall a replay).
        let own = match channel {
            Channel::Sensors => Some(bytemuck::pod_read_unaligned::<SensorSample>(payload).tick),
            Channel::Estimate => Some(bytemuck::pod_read_unaligned::<Estimate>(payload).tick),
            Channel::Command => Some(bytemuck::pod_read_unaligned::<Command>(payload).tick),
            Channel::Applied => None,
        };
        if let Some(own) = own.filter(|t| *t != tick) {
            return Ok((log, Some(fail(format!("the {} message says tick {own}, framed as tick {tick}", channel.name())))));
        }
        let t = pending.get_or_insert(LoggedTick {
            tick,
            sample: SensorSample::default(),
            estimate: Estimate::default(),
            command: Command::default(),
            applied: Applied::default(),
        });
        match channel {
            Channel::Sensors => t.sample = bytemuck::pod_read_unaligned(payload),
            Channel::Estimate => t.estimate = bytemuck::pod_read_unaligned(payload),
            Channel::Command => t.command = bytemuck::pod_read_unaligned(payload),
            Channel::Applied => {
                t.applied = bytemuck::pod_read_unaligned(payload);
                log.ticks.push(pending.take().expect("set above"));
            }
        }
        index += 1;
        log.records = index;
    }
    if pending.is_some() {
        let reason = format!("tick {} is incomplete: the log ends after {} of its 4 records", index / 4, index % 4);
        return Ok((log, Some(LogError::Record { record: index, offset: buf.len() as u64, reason })));
    }
    let ticks = log.ticks.len() as u64;
    Ok((log, Some(LogError::Truncated { ticks })))
}

/// Check the trailer's payload against the records read before it (`in_tick`:
/// a tick's records were cut short; `after`: bytes that follow the trailer).
fn check_trailer(log: &Log, in_tick: bool, payload: &[u8], digest: &Sha256, after: usize) -> Result<LogEnd, String> {
    if in_tick {
        return Err(format!("the trailer cuts tick {} short", log.ticks.len()));
    }
    if payload.len() != std::mem::size_of::<Trailer>() {
        return Err(format!("the trailer is {} bytes, expected {}", payload.len(), std::mem::size_of::<Trailer>()));
    }
    let t: Trailer = bytemuck::pod_read_unaligned(payload);
    if (t.ticks, t.records) != (log.ticks.len() as u64, log.records) {
        return Err(format!(
            "the trailer counts {} ticks and {} records, the log holds {} and {}",
            t.ticks,
            t.records,
            log.ticks.len(),
            log.records
        ));
    }
    if t.digest[..] != digest.clone().finalize()[..] {
        return Err("the trailer's SHA-256 of the records does not match them (records were altered)".into());
    }
    if after > 0 {
        return Err(format!("{after} bytes follow the trailer"));
    }
    LogEnd::from_u32(t.end).ok_or_else(|| format!("the trailer's end code {} is unknown", t.end))
}

/// Read a whole log; any damage is an error.
pub fn read_log(path: &Path) -> Result<Log, LogError> {
    match read_log_prefix(path)? {
        (log, None) => Ok(log),
        (_, Some(e)) => Err(e),
    }
}
