//! The files of one run, written as it goes: trajectory.csv, misses.csv,
//! the record log (`--record`) and the MCAP file (`--mcap`) tick by tick;
//! the plots and summary.json at the end.

use super::{CommandError, RunOutcome};
use crate::mcap_export::{McapRunInfo, McapWriter};
use crate::output::OutputDir;
use crate::plot::RefLine;
use crate::record::{LogEnd, LogHeader, LogWriter};
use crate::run_report::{LosTrace, MissesWriter, TickMetrics, TrajectoryWriter};
use crate::scenario::Scenario;
use crate::scheduler::{Mode, RunError, TickRecord};
use crate::time_chart::TimeChart;
use std::path::PathBuf;

/// Create the record log of a run of `scn` at `path` (`--record`).
pub fn create_log(path: &std::path::Path, scn: &Scenario, transport: &str, mode: Mode) -> Result<LogWriter, CommandError> {
    let header = log_header(scn, transport, mode)?;
    LogWriter::create(path, &header).map_err(|e| CommandError::Usage(format!("cannot create {}: {e}", path.display())))
}

/// Start the MCAP file of a run of `scn` at `path` (`--mcap`); a path that
/// cannot be created is a usage error, found before the run starts.
pub fn create_mcap(path: &std::path::Path, scn: &Scenario, transport: &str, mode: Mode) -> Result<McapWriter, CommandError> {
    crate::commands::replay::check_mcap_path(path)?;
    let info = McapRunInfo::from_header(&log_header(scn, transport, mode)?, "run".into(), true);
    McapWriter::create(path, &info).map_err(|e| CommandError::Usage(e.to_string()))
}

/// What a log's header (and an MCAP file's metadata) says of a run of `scn`.
fn log_header(scn: &Scenario, transport: &str, mode: Mode) -> Result<LogHeader, CommandError> {
    Ok(LogHeader {
        finepoint_version: env!("CARGO_PKG_VERSION").to_string(),
        scenario_name: scn.name.clone(),
        scenario_toml: toml::to_string(scn).map_err(|e| CommandError::Usage(format!("cannot serialise the scenario: {e}")))?,
        seed: scn.seed,
        transport: transport.to_string(),
        mode: match mode {
            Mode::Lockstep => "lockstep".into(),
            Mode::Paced { speedup } => format!("paced x{speedup}"),
        },
        contract_version: finepoint_msgs::CONTRACT_VERSION,
    })
}

/// How a run ended, as its log's trailer says: completed (every tick ran,
/// whatever its verdict), interrupted, or failed part-way.
pub fn log_end(failure: Option<&RunError>) -> LogEnd {
    match failure {
        None => LogEnd::Completed,
        Some(RunError::Interrupted { .. }) => LogEnd::Interrupted,
        Some(_) => LogEnd::Failed,
    }
}

/// The files of one run, written as it goes: trajectory.csv streams row by
/// row, the log (with `--record`) record by record; the plots and the
/// summary follow at the end ([`RunFiles::finish`]).
pub struct RunFiles {
    out: OutputDir,
    trajectory: TrajectoryWriter,
    /// misses.csv (paced runs only).
    misses: Option<MissesWriter>,
    log: Option<LogWriter>,
    mcap: Option<McapWriter>,
}

impl RunFiles {
    /// Start the files of a run of `scn` in `out` (and the log at `record`).
    pub fn create(
        out: OutputDir,
        record: Option<&std::path::Path>,
        scn: &Scenario,
        transport: &str,
        mode: Mode,
    ) -> Result<Self, CommandError> {
        let log = match record {
            Some(path) => Some(create_log(path, scn, transport, mode)?),
            None => None,
        };
        let misses = match mode {
            Mode::Paced { .. } => Some(MissesWriter::create(&out)?),
            Mode::Lockstep => None,
        };
        Ok(Self { trajectory: TrajectoryWriter::create(&out)?, misses, out, log, mcap: None })
    }

    /// Also write the run as MCAP ([`create_mcap`]).
    pub fn with_mcap(mut self, w: McapWriter) -> Self {
        self.mcap = Some(w);
        self
    }

    /// Take one finished tick.
    pub fn push(&mut self, r: &TickRecord, m: &TickMetrics) -> Result<(), RunError> {
        self.trajectory.push(r, m).map_err(|e| RunError::Record(e.to_string()))?;
        if let Some(w) = self.misses.as_mut() {
            w.push(r, m).map_err(|e| RunError::Record(e.to_string()))?;
        }
        if let Some(w) = self.mcap.as_mut() {
            w.write_tick(r, m).map_err(|e| RunError::Record(e.to_string()))?;
        }
        match self.log.as_mut() {
            Some(w) => w.write_tick(r).map_err(|e| RunError::Record(e.to_string())),
            None => Ok(()),
        }
    }

    /// Finish trajectory.csv, misses.csv and the log (its trailer saying
    /// `end`), write pointing.svg, latency.{hgrm,svg} and summary.json;
    /// returns every path written.
    pub fn finish(self, o: &RunOutcome, end: LogEnd) -> Result<Vec<PathBuf>, CommandError> {
        let scn = &o.scenario;
        let mut trajectory = self.trajectory;
        let wheels = trajectory.wheels.take();
        let (csv, trace, los) = trajectory.finish()?;
        let latency = &o.stats.latency;
        let p = &o.summary.pointing;
        let title = format!(
            "{}: LOS error, {} ticks — RMS {:.3}″, after {} s {:.3}″",
            scn.name, o.summary.ticks, o.summary.rms_los_arcsec, p.settled_after_s, p.rms_los_arcsec
        );
        // The data first (the streams, the log, summary.json), the plots
        // after: a plot that cannot be written loses no data file.
        let mut written = vec![csv];
        if let Some(m) = self.misses {
            written.push(m.finish()?);
        }
        if let Some(w) = self.log {
            let records = w.records();
            // Written while running: an I/O failure here is the run's (exit 1).
            written.push(w.finish(end).map_err(|e| RunError::Record(format!("cannot finish the record log: {e}")))?);
            eprintln!("recorded {records} records");
        }
        written.push(self.out.write_json("summary.json", &o.summary)?);
        written.push(trace.plot(&title, &self.out)?);
        written.push(los_plot(&los, o, &self.out)?);
        written.push(latency.write_hgrm(&self.out, scn.clock.duration_s)?);
        let latency_title = format!("{}: latency ({}, {})", scn.name, o.summary.transport, o.summary.mode);
        written.push(latency.write_svg(&self.out, &latency_title)?);
        if let Some(w) = wheels {
            let title = format!("{}: reaction-wheel speeds, {} ticks", scn.name, o.summary.ticks);
            written.push(w.plot(&title, scn.actuator.wheels.speed_limit_rpm, &self.out)?);
        }
        if let Some(w) = self.mcap {
            let messages = w.messages();
            // Written while running: an I/O failure here is the run's (exit 1).
            written.push(w.finish().map_err(|e| RunError::Record(format!("cannot finish the MCAP file: {e}")))?);
            eprintln!("wrote {messages} MCAP messages");
        }
        Ok(written)
    }
}

/// los.svg: the LOS error against time, with the settling threshold, the
/// start of the settled window and the settling time.
fn los_plot(los: &LosTrace, o: &RunOutcome, out: &OutputDir) -> Result<PathBuf, CommandError> {
    let p = &o.summary.pointing;
    let mut vlines = vec![RefLine { at: p.settled_after_s, label: format!("settled window from {} s", p.settled_after_s) }];
    if let Some(t) = p.settling_time_s {
        vlines.push(RefLine { at: t, label: format!("settled at {t:.1} s") });
    }
    let span = match los.span() {
        1 => String::new(),
        n => format!(", each point the max of {n} ticks"),
    };
    Ok(TimeChart {
        title: format!(
            "{}: line-of-sight error — settled RMS {:.3}″, p99 {:.3}″, max {:.3}″{span}",
            o.scenario.name, p.rms_los_arcsec, p.p99_los_arcsec, p.max_los_arcsec
        ),
        y_label: "LOS error [arcsec]".into(),
        points: los.points().to_vec(),
        hlines: vec![RefLine { at: p.settle_threshold_arcsec, label: format!("threshold {}″", p.settle_threshold_arcsec) }],
        vlines,
    }
    .write(out, "los.svg")?)
}
