//! `finepoint replay FILE.fplog` and `finepoint log FILE.fplog`.

use super::run::Transport;
use super::CommandError;
use crate::output::OutputDir;
use crate::record::{export_csv, read_log, read_log_prefix, replay_with_stop, Channel};
use crate::run_report::digest_log;
use std::path::{Path, PathBuf};

/// Replay a log; Ok(true) when identical, Ok(false) after printing the first difference.
pub fn run_replay(
    path: &Path,
    transport: &Transport,
    full: bool,
    stop: Option<&std::sync::atomic::AtomicBool>,
) -> Result<bool, CommandError> {
    let log = read_log(path)?;
    let report = replay_with_stop(&log, transport, full, stop)?;
    match report.difference {
        None => {
            println!("identical: {} ticks, {} records", report.ticks, report.records);
            Ok(true)
        }
        Some(d) => {
            println!("differs at tick {} on channel {}: field {} was {} and is now {}", d.tick, d.channel, d.field, d.old, d.new);
            Ok(false)
        }
    }
}

/// Print a log's header and per-channel counts (or, with `scenario`, the
/// recorded scenario as TOML); optionally export CSV.
pub fn run_log(path: &Path, csv: Option<&PathBuf>, scenario: bool) -> Result<(), CommandError> {
    let (log, damage) = read_log_prefix(path)?;
    let h = &log.header;
    if scenario {
        // As recorded: the resolved scenario the run used, `--set` overrides listed in `overrides`.
        print!("{}", h.scenario_toml);
        if !h.scenario_toml.ends_with('\n') {
            println!();
        }
        return damage.map_or(Ok(()), |e| Err(e.into()));
    }
    println!("{}", path.display());
    println!("  finepoint version  {}", h.finepoint_version);
    println!("  scenario           {} (seed {})", h.scenario_name, h.seed);
    println!("  transport, mode    {}, {}", h.transport, h.mode);
    println!("  ticks              {}", log.ticks.len());
    let per_channel = log.ticks.len();
    for c in [Channel::Sensors, Channel::Estimate, Channel::Command, Channel::Applied] {
        println!("  {:<18} {} records of {} bytes", c.name(), per_channel, c.payload_len());
    }
    let missed = log.ticks.iter().filter(|t| t.applied.flags & crate::record::Applied::COMMAND_MISSED != 0).count();
    println!("  deadline misses    {missed}");
    println!("  digest             {}", digest_log(&log));
    if let Some(dir) = csv {
        let out = OutputDir::create(dir)?;
        for p in export_csv(&log, &out)? {
            eprintln!("wrote {}", p.display());
        }
    }
    match damage {
        None => Ok(()),
        Some(e) => Err(e.into()),
    }
}
