//! The MCAP file of a run or a log: schemas, channels and metadata at the
//! start, one message per channel per tick, LZ4-compressed chunks, written
//! to `OUT.partial` and renamed into place by [`McapWriter::finish`].

use super::{messages, schema, topics};
use crate::record::{partial_path, LogHeader};
use crate::run_report::TickMetrics;
use crate::scheduler::TickRecord;
use finepoint_msgs::{Command, Estimate, SensorSample};
use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, WriteOptions, Writer};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Why an MCAP file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum McapExportError {
    /// The file could not be created.
    #[error("cannot create {path}: {source}")]
    Create {
        /// The MCAP file asked for.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// Writing failed part-way.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The MCAP file.
        path: PathBuf,
        /// What the mcap crate reported.
        source: mcap::McapError,
    },
}

/// What the file's metadata records say about the run.
#[derive(Debug, Clone)]
pub struct McapRunInfo {
    /// Scenario name.
    pub scenario_name: String,
    /// The full scenario as resolved TOML.
    pub scenario_toml: String,
    /// The scenario seed (every random stream derives from it).
    pub seed: u64,
    /// Version of finepoint that ran it.
    pub finepoint_version: String,
    /// "ipc", "inproc" or "direct".
    pub transport: String,
    /// "lockstep" or "paced xS".
    pub mode: String,
    /// Where the messages come from: "run", or "log FILE".
    pub source: String,
    /// Whether the truth channels are written.
    pub truth: bool,
}

impl McapRunInfo {
    /// What a log header says of the run, with where the messages come
    /// from and whether the truth channels are written.
    pub fn from_header(h: &LogHeader, source: String, truth: bool) -> Self {
        Self {
            scenario_name: h.scenario_name.clone(),
            scenario_toml: h.scenario_toml.clone(),
            seed: h.seed,
            finepoint_version: h.finepoint_version.clone(),
            transport: h.transport.clone(),
            mode: h.mode.clone(),
            source,
            truth,
        }
    }
}

/// Target uncompressed size of a chunk, bytes (the crate's default, 1 MiB).
pub const CHUNK_BYTES: u64 = 1024 * 1024;

/// An MCAP file being written.
pub struct McapWriter {
    /// The crate's writer (taken by [`McapWriter::finish`]).
    out: Option<Writer<BufWriter<File>>>,
    path: PathBuf,
    partial: PathBuf,
    /// Channel ids in the order of [`topics::ALL`] (truth ones 0 when not written).
    ids: [u16; 7],
    truth: bool,
    buf: Vec<u8>,
    messages: u64,
    finished: bool,
}

/// Dropped unfinished with no message written (the run never started),
/// the `.partial` file goes: there is nothing to keep.
impl Drop for McapWriter {
    fn drop(&mut self) {
        if !self.finished && self.messages == 0 {
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}

fn metadata(info: &McapRunInfo) -> [Metadata; 2] {
    let run = BTreeMap::from([
        ("scenario_name".to_string(), info.scenario_name.clone()),
        ("seed".to_string(), info.seed.to_string()),
        ("finepoint_version".to_string(), info.finepoint_version.clone()),
        ("transport".to_string(), info.transport.clone()),
        ("mode".to_string(), info.mode.clone()),
        ("source".to_string(), info.source.clone()),
        ("truth".to_string(), info.truth.to_string()),
        ("log_time".to_string(), "simulated time t_k, ns".to_string()),
        ("publish_time".to_string(), "CLOCK_MONOTONIC stamp of the message's publish, ns".to_string()),
    ]);
    let scenario = BTreeMap::from([("toml".to_string(), info.scenario_toml.clone())]);
    [Metadata { name: "finepoint.run".into(), metadata: run }, Metadata { name: "finepoint.scenario".into(), metadata: scenario }]
}

impl McapWriter {
    /// Start the file at `path` (into `path.partial` until finished).
    pub fn create(path: &Path, info: &McapRunInfo) -> Result<Self, McapExportError> {
        let partial = partial_path(path);
        let file = File::create(&partial).map_err(|source| McapExportError::Create { path: path.to_path_buf(), source })?;
        let fail = |source| McapExportError::Write { path: path.to_path_buf(), source };
        let opts = WriteOptions::new()
            .compression(Some(Compression::Lz4))
            .chunk_size(Some(CHUNK_BYTES))
            .library(format!("finepoint {} (mcap-rs)", info.finepoint_version));
        let mut out = opts.create(BufWriter::new(file)).map_err(fail)?;
        let schemas = [
            (
                "finepoint.SensorSample",
                schema::wire("finepoint.SensorSample", "The sensor sample of tick k", &SensorSample::default()),
            ),
            ("finepoint.Estimate", schema::wire("finepoint.Estimate", "The estimator's output for tick k", &Estimate::default())),
            (
                "finepoint.Command",
                schema::wire("finepoint.Command", "The command the scheduler used at tick k", &Command::default()),
            ),
            ("finepoint.Applied", schema::applied()),
            ("foxglove.PoseInFrame", schema::pose_in_frame()),
            ("finepoint.TruthPointing", schema::pointing()),
            ("finepoint.LatencySplit", schema::latency()),
        ];
        let mut ids = [0u16; 7];
        for (i, ((name, doc), topic)) in schemas.iter().zip(topics::ALL).enumerate() {
            if topics::is_truth(topic) && !info.truth {
                continue;
            }
            let data = serde_json::to_vec(doc).expect("a schema serialises");
            let schema_id = out.add_schema(name, "jsonschema", &data).map_err(fail)?;
            ids[i] = out.add_channel(schema_id, topic, "json", &BTreeMap::new()).map_err(fail)?;
        }
        for m in metadata(info) {
            out.write_metadata(&m).map_err(fail)?;
        }
        Ok(Self {
            out: Some(out),
            path: path.to_path_buf(),
            partial,
            ids,
            truth: info.truth,
            buf: Vec::with_capacity(8192),
            messages: 0,
            finished: false,
        })
    }

    fn put(&mut self, channel: usize, r: &TickRecord, publish_time: u64) -> Result<(), McapExportError> {
        let header = MessageHeader {
            channel_id: self.ids[channel],
            sequence: u32::try_from(r.sample.tick).unwrap_or(u32::MAX),
            log_time: r.sample.t_ns,
            publish_time,
        };
        let out = self.out.as_mut().expect("open until finish");
        out.write_to_known_channel(&header, &self.buf)
            .map_err(|source| McapExportError::Write { path: self.path.clone(), source })?;
        self.messages += 1;
        Ok(())
    }

    /// Write one finished tick: a message on every channel, log time t_k.
    pub fn write_tick(&mut self, r: &TickRecord, m: &TickMetrics) -> Result<(), McapExportError> {
        let (released, commanded) = (r.sample.publish_mono_ns, r.command.publish_mono_ns);
        messages::wire(&mut self.buf, &r.sample);
        self.put(0, r, released)?;
        messages::wire(&mut self.buf, &r.estimate);
        self.put(1, r, r.estimate.publish_mono_ns)?;
        messages::wire(&mut self.buf, &r.command);
        self.put(2, r, commanded)?;
        messages::applied(&mut self.buf, r);
        self.put(3, r, commanded)?;
        if self.truth {
            messages::attitude(&mut self.buf, r);
            self.put(4, r, released)?;
            messages::pointing(&mut self.buf, r, m);
            self.put(5, r, released)?;
        }
        messages::latency(&mut self.buf, r);
        self.put(6, r, commanded)
    }

    /// Messages written so far.
    pub fn messages(&self) -> u64 {
        self.messages
    }

    /// Write the summary and footer, flush, and move the file into place.
    pub fn finish(mut self) -> Result<PathBuf, McapExportError> {
        let fail = |source| McapExportError::Write { path: self.path.clone(), source };
        let mut out = self.out.take().expect("open until finish");
        out.finish().map_err(fail)?;
        let io = |e: std::io::Error| fail(mcap::McapError::Io(e));
        out.into_inner().flush().map_err(io)?;
        std::fs::rename(&self.partial, &self.path).map_err(io)?;
        self.finished = true;
        Ok(self.path.clone())
    }
}
