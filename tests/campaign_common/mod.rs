//! Helpers of the campaign tests (closed-loop, spectrum and Slurm): the
//! binary's output, paths in the repository, and the campaign outputs
//! compared between a sharded and an unsharded run.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `finepoint args…`, run to completion.
pub fn finepoint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).output().unwrap()
}

/// stdout and stderr of `o`, for messages.
pub fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// A path in the repository.
pub fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// `finepoint campaign FILE --out OUT extra…`.
pub fn run_campaign(file: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["campaign", file.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    finepoint(&args)
}

/// A JSON file.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// `dir`/summary.json without its `throughput` (the one part a merge cannot
/// reproduce); it must have one.
pub fn summary_without_throughput(dir: &Path) -> serde_json::Value {
    let mut s = json(&dir.join("summary.json"));
    s.as_object_mut().unwrap().remove("throughput").expect("summary.json has throughput");
    s
}

/// The lines of `dir`/trials.jsonl.
pub fn lines(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("trials.jsonl")).unwrap().lines().map(str::to_string).collect()
}

/// `campaign` (a parsed campaign file, its `scenario` path relative to it)
/// with its first sweep replaced by the per-axis telescope σ of `totals`
/// (total sensing error = √2 × per axis), paper-demo as the base and
/// `trials` per level, written into `dir`: the file's path.
pub fn sweep_at_totals(mut v: toml::Value, totals: &[f64], trials: i64, dir: &Path) -> PathBuf {
    let per_axis: Vec<toml::Value> = totals.iter().map(|t| toml::Value::Float(t / 2f64.sqrt())).collect();
    let sweep = v["sweep"][0].as_table_mut().unwrap();
    sweep.remove("geometric");
    sweep.insert("values".into(), toml::Value::Array(per_axis));
    v["scenario"] = toml::Value::String(repo("configs/paper-demo.toml").display().to_string());
    v["trials_per_level"] = toml::Value::Integer(trials);
    let file = dir.join("pvs.toml");
    std::fs::write(&file, toml::to_string(&v).unwrap()).unwrap();
    file
}
