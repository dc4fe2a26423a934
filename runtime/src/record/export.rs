//! `finepoint log --csv DIR`: each channel as a CSV file, one column per
//! deterministic field element plus the timing stamps.

use super::fields::{applied_columns, field_values, Exported};
use super::format::Applied;
use super::reader::{Log, LoggedTick};
use crate::output::{OutputDir, OutputError};
use finepoint_msgs::Deterministic;
use std::path::PathBuf;

fn header<T: Deterministic>(timing: &[&str]) -> Vec<String> {
    let mut h = Vec::new();
    for f in T::FIELDS {
        if f.count == 1 {
            h.push(f.name.to_string());
        } else {
            h.extend((0..f.count).map(|i| format!("{}_{i}", f.name)));
        }
    }
    h.extend(timing.iter().map(|s| s.to_string()));
    h
}

fn values<T: Deterministic>(m: &T, timing: &[u64]) -> Vec<String> {
    let mut out: Vec<String> = field_values(m).iter().flat_map(|(_, e)| e.iter().map(|v| v.to_string())).collect();
    out.extend(timing.iter().map(|t| t.to_string()));
    out
}

fn write(out: &OutputDir, name: &str, header: Vec<String>, rows: Vec<Vec<String>>) -> Result<PathBuf, OutputError> {
    let path = out.path(name);
    let err = |source: csv::Error| OutputError::Csv { path: path.clone(), source };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header).map_err(err)?;
    for r in rows {
        w.write_record(&r).map_err(err)?;
    }
    let bytes = w.into_inner().map_err(|e| err(e.into_error().into()))?;
    out.write_bytes(name, &bytes)
}

fn channel<T: Exported>(
    out: &OutputDir,
    name: &str,
    t: &[LoggedTick],
    pick: fn(&LoggedTick) -> &T,
) -> Result<PathBuf, OutputError> {
    write(out, name, header::<T>(T::TIMING), t.iter().map(|x| values(pick(x), &pick(x).timing())).collect())
}

/// Write sensors.csv, estimate.csv, command.csv and applied.csv.
pub fn export_csv(log: &Log, out: &OutputDir) -> Result<Vec<PathBuf>, OutputError> {
    let t = &log.ticks;
    Ok(vec![
        channel(out, "sensors.csv", t, |x| &x.sample)?,
        channel(out, "estimate.csv", t, |x| &x.estimate)?,
        channel(out, "command.csv", t, |x| &x.command)?,
        write(
            out,
            "applied.csv",
            applied_columns(0, &Applied::default()).map(|(n, _)| n.to_string()).to_vec(),
            t.iter().map(|x| applied_columns(x.tick, &x.applied).map(|(_, v)| v.to_string()).to_vec()).collect(),
        )?,
    ])
}
