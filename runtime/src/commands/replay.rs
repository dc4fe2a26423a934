//! `finepoint replay FILE.fplog` and `finepoint log FILE.fplog`.

use super::run::Transport;
use super::CommandError;
use crate::junit::{TestCase, TestSuite};
use crate::output::OutputDir;
use crate::record::{export_csv, read_log, read_log_prefix, replay_with_stop, Channel, DiffSummary, Extreme, LogEnd};
use crate::run_report::digest_log;
use std::path::{Path, PathBuf};

/// Replay a log; Ok(true) when identical, Ok(false) after printing the
/// first difference; with `junit`, the verdict as one JUnit case too.
pub fn run_replay(
    path: &Path,
    transport: &Transport,
    full: bool,
    stop: Option<&std::sync::atomic::AtomicBool>,
    junit: Option<&Path>,
) -> Result<bool, CommandError> {
    let started = std::time::Instant::now();
    if let Some(j) = junit {
        crate::junit::check_junit_path(j).map_err(CommandError::Usage)?;
    }
    let log = read_log(path)?;
    let report = replay_with_stop(&log, transport, full, stop)?;
    if let Some(k) = report.late_fallback_at {
        eprintln!(
            "note: tick {k}'s recorded command is a late-solve fallback (a paced run's solve reached \
             its wall-clock budget, a decision replay cannot repeat): estimator and controller are compared on ticks 0–{} only",
            k.saturating_sub(1)
        );
    }
    let mut case = TestCase::new(format!("finepoint.replay.{}", log.header.scenario_name), "replay", 0.0);
    case.properties = vec![
        ("log".into(), path.display().to_string()),
        ("ticks".into(), report.ticks.to_string()),
        ("full".into(), full.to_string()),
    ];
    let identical = match report.difference {
        None => {
            let end = match log.end {
                Some(e @ (LogEnd::Failed | LogEnd::Interrupted)) => format!(" (the recorded run {} after them)", e.name()),
                _ => String::new(),
            };
            println!("identical: {} ticks, {} records{end}", report.ticks, report.records);
            true
        }
        Some(d) => {
            let first = format!(
                "differs at tick {} on channel {}: field {} was {} and is now {}",
                d.tick, d.channel, d.field, d.old, d.new
            );
            println!("{first}");
            print!("{}", difference_text(&report.summary, report.ticks));
            case = case.failed(first);
            false
        }
    };
    if let Some(j) = junit {
        let time_s = started.elapsed().as_secs_f64();
        case.time_s = time_s;
        let suite = TestSuite { name: format!("replay {}", path.display()), time_s, cases: vec![case] };
        eprintln!("wrote {}", suite.write_to(j)?.display());
    }
    Ok(identical)
}

/// What a user needs after a difference: how much differs, by how much,
/// and what that suggests (docs/record-replay.md, "When replay differs").
pub fn difference_text(s: &DiffSummary, ticks: u64) -> String {
    let extreme = |kind: &str, e: &Option<Extreme>| match e {
        Some(e) => format!(
            "  largest {kind} difference {:.3e}: {} {} at tick {} (was {:e}, is now {:e})\n",
            e.size, e.channel, e.field, e.tick, e.old, e.new
        ),
        None => format!("  largest {kind} difference: none among the floating-point fields\n"),
    };
    let mut out =
        String::from("  (\"was\" = recorded in the log; \"is now\" = what this build computes from the same recorded inputs)\n");
    out.push_str(&format!(
        "  {} field values differ ({} of them integers: counters, flags, status codes) on {} of {} ticks\n",
        s.fields, s.integer_fields, s.ticks, ticks
    ));
    out.push_str(&extreme("absolute", &s.max_abs));
    out.push_str(&extreme("relative", &s.max_rel));
    out.push_str(if s.looks_like_rounding() {
        "  every difference is a floating-point one of at most 1e-9 relative: this looks like rounding\n  \
         (another compiler, CPU or libm), not a change of behaviour\n"
    } else {
        "  integer fields differ or a relative difference exceeds 1e-9: this looks like a change of behaviour\n"
    });
    out.push_str("  see docs/record-replay.md, \"When replay differs\" (re-record deliberately with `run … --record`)\n");
    out
}

/// Print a log's header and per-channel counts (or, with `scenario`, the
/// recorded scenario as TOML); optionally export CSV and MCAP.
pub fn run_log(path: &Path, csv: Option<&PathBuf>, mcap: Option<&PathBuf>, scenario: bool) -> Result<(), CommandError> {
    let (log, damage) = read_log_prefix(path)?;
    if let Some(out) = mcap {
        check_mcap_path(out)?;
    }
    // An unwritable --csv is refused before anything is printed or exported.
    let out = csv.map(OutputDir::create).transpose()?;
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
    let end = log.end.map_or("no trailer (see below)", LogEnd::name);
    println!("  run ended          {end}");
    if let Some(out) = out {
        for p in export_csv(&log, &out)? {
            eprintln!("wrote {}", p.display());
        }
    }
    if let Some(out) = mcap {
        write_mcap(&log, path, out)?;
    }
    match damage {
        None => Ok(()),
        Some(e) => Err(e.into()),
    }
}

/// Refuse an MCAP path that cannot be written (exit 2, before any work):
/// a directory, a file in a folder that does not exist or cannot take one.
pub fn check_mcap_path(out: &Path) -> Result<(), CommandError> {
    crate::output::check_file_path("--mcap", out, "run.mcap").map_err(CommandError::Usage)
}

fn write_mcap(log: &crate::record::Log, path: &Path, out: &Path) -> Result<(), CommandError> {
    use crate::mcap_export::{export_log, LogExportError, McapExportError};
    let done = export_log(log, path, out).map_err(|e| match e {
        LogExportError::Scenario(e) => CommandError::Scenario(e),
        LogExportError::Plant(e) => CommandError::Run(e),
        LogExportError::Mcap(e @ McapExportError::Create { .. }) => CommandError::Usage(e.to_string()),
        LogExportError::Mcap(e) => CommandError::Run(crate::scheduler::RunError::Record(e.to_string())),
    })?;
    if let Some(d) = &done.truth_mismatch {
        eprintln!(
            "note: this build's plant does not reproduce the log's sensor samples (tick {}, field {}: was {}, is now {}): \
             the truth channels are left out (see `finepoint replay --full`)",
            d.tick, d.field, d.old, d.new
        );
    }
    eprintln!("wrote {} ({} ticks, {} messages)", done.path.display(), done.ticks, done.messages);
    Ok(())
}
