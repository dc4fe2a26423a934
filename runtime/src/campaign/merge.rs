//! `finepoint campaign merge DIR… --out DIR`: combine shard outputs into
//! exactly the unsharded result — the trial lines verbatim, sorted by index,
//! and every statistic recomputed from them. Refuses shards of different
//! campaigns, missing or duplicated shards, incomplete shards, and any
//! trial line that is not what the campaign draws for its index or a
//! trials.jsonl that is not the one its campaign.json was sealed with
//! (see [`super::verify`]).

pub use super::merge_error::MergeError;
use super::report::{write_outputs, Manifest, Work};
use super::summary::CampaignSummary;
use super::verify::{check_line, check_seal, shard_plan};
use super::CampaignError;
use crate::output::OutputDir;
use std::path::{Path, PathBuf};

fn read(path: &Path) -> Result<String, MergeError> {
    std::fs::read_to_string(path).map_err(|source| MergeError::Read { path: path.to_path_buf(), source })
}

/// Checked shards, ready to be written as one campaign.
#[derive(Debug, Clone)]
pub struct Shards {
    /// The merged manifest: the shards' campaign, no shard, their work summed.
    pub manifest: Manifest,
    /// Every trial line, sorted by index.
    pub lines: Vec<String>,
    /// The shard directories, in the order given.
    pub dirs: Vec<PathBuf>,
    /// Each shard's `[i, n]` and its own work (its trials, wall time and
    /// jobs: the merged manifest's work sums them), in the order given.
    pub work: Vec<([u64; 2], Work)>,
}

/// Refuse an `out` that is one of the shard directories `dirs` (the merge
/// would overwrite the shard it reads).
pub fn check_out(dirs: &[PathBuf], out: &Path) -> Result<(), MergeError> {
    let Ok(target) = std::fs::canonicalize(out) else { return Ok(()) };
    match dirs.iter().find(|d| std::fs::canonicalize(d).is_ok_and(|d| d == target)) {
        Some(dir) => Err(MergeError::OutIsInput { out: out.to_path_buf(), dir: dir.clone() }),
        None => Ok(()),
    }
}

/// Merge closed-loop shard directories into `out`; returns the merged summary.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<CampaignSummary, CampaignError> {
    check_out(dirs, out)?;
    let shards = collect_shards(dirs)?;
    let out = OutputDir::create(out)?;
    write_outputs(&out, &shards.manifest, &shards.lines)
}

/// Read and check shard directories of any kind: one campaign (same kind
/// and digest), one split, each shard once, none missing or incomplete.
pub fn collect_shards(dirs: &[PathBuf]) -> Result<Shards, CampaignError> {
    let first = dirs.first().ok_or(MergeError::Empty)?;
    let mut shards: Vec<(PathBuf, Manifest, [u64; 2])> = Vec::new();
    for dir in dirs {
        let path = dir.join("campaign.json");
        let m: Manifest = serde_json::from_str(&read(&path)?)
            .map_err(|e| MergeError::Manifest { path: path.clone(), message: e.to_string() })?;
        if m.kind == super::Kind::Spectrum && m.spectrum.is_none() {
            let message = "a spectrum campaign's manifest must state its sampling (`spectrum`)".to_string();
            return Err(MergeError::Manifest { path, message }.into());
        }
        let shard = m.shard.ok_or_else(|| MergeError::NotAShard { dir: dir.clone() })?;
        if let Some(done) = m.interrupted_after {
            let message = format!("was interrupted after {done} trials (SIGINT/SIGTERM): rerun shard {}/{}", shard[0], shard[1]);
            return Err(MergeError::Incomplete { dir: dir.clone(), message }.into());
        }
        if let Some((d0, m0, s0)) = shards.first() {
            if m0.kind != m.kind {
                let (a, b, ka, kb) = (d0.clone(), dir.clone(), m0.kind.name(), m.kind.name());
                return Err(MergeError::DifferentKinds { a, ka, b, kb }.into());
            }
            if m0.digest != m.digest {
                return Err(MergeError::DifferentCampaigns {
                    a: d0.clone(),
                    b: dir.clone(),
                    da: m0.digest.clone(),
                    db: m.digest.clone(),
                }
                .into());
            }
            if s0[1] != shard[1] {
                let (a, b) = (d0.clone(), dir.clone());
                return Err(MergeError::DifferentCounts { a, ia: s0[0], na: s0[1], b, ib: shard[0], nb: shard[1] }.into());
            }
        }
        if let Some((d, _, _)) = shards.iter().find(|(_, _, s)| s[0] == shard[0]) {
            return Err(MergeError::Duplicate { i: shard[0], n: shard[1], a: d.clone(), b: dir.clone() }.into());
        }
        shards.push((dir.clone(), m, shard));
    }
    let n = shards[0].2[1];
    let missing: Vec<u64> = (0..n).filter(|i| !shards.iter().any(|(_, _, s)| s[0] == *i)).collect();
    if !missing.is_empty() {
        return Err(MergeError::Missing { missing, n }.into());
    }
    let manifest0 = shards[0].1.clone();
    let mut lines: Vec<(u64, String)> = Vec::new();
    let mut work = Work::default();
    let mut per_shard = Vec::with_capacity(shards.len());
    let mut plan: Option<(Option<super::PlanSource>, super::Plan)> = None;
    for (dir, m, [i, n]) in &shards {
        if plan.as_ref().is_none_or(|(source, _)| *source != m.plan) {
            plan = Some((m.plan.clone(), shard_plan(dir, m)?));
        }
        let (_, plan) = plan.as_ref().expect("set above");
        if plan.trials() != m.trials {
            let message = format!("`trials` = {}, but its plan has {} trials (edited)", m.trials, plan.trials());
            return Err(MergeError::Manifest { path: dir.join("campaign.json"), message }.into());
        }
        let text = read(&dir.join("trials.jsonl"))?;
        let mut indices = Vec::new();
        for (k, l) in text.lines().enumerate() {
            indices.push(check_line(dir, plan, [*i, *n], k + 1, l)?);
        }
        let expected = (0..m.trials).filter(|k| k % n == *i).count();
        if indices.len() != expected {
            let message = format!("holds {} trials, shard {i}/{n} has {expected}", indices.len());
            return Err(MergeError::Incomplete { dir: dir.clone(), message }.into());
        }
        check_seal(dir, m, text.as_bytes())?;
        lines.extend(indices.into_iter().zip(text.lines().map(str::to_string)));
        work.trials += m.work.trials;
        work.ticks += m.work.ticks;
        work.wall_s += m.work.wall_s;
        work.jobs += m.work.jobs;
        per_shard.push(([*i, *n], m.work));
    }
    lines.sort_by_key(|(i, _)| *i);
    if let Some(w) = lines.windows(2).find(|w| w[0].0 == w[1].0) {
        let message = format!("trial {} appears twice", w[0].0);
        return Err(MergeError::Incomplete { dir: first.clone(), message }.into());
    }
    let manifest = Manifest { shard: None, work, ..manifest0 };
    let lines: Vec<String> = lines.into_iter().map(|(_, l)| l).collect();
    Ok(Shards { manifest, lines, dirs: dirs.to_vec(), work: per_shard })
}
