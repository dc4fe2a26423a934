//! Why campaign shards could not be merged, naming the shard (and the
//! line and field when a trial line is at fault).

use std::path::PathBuf;

/// Why shards could not be merged.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// No directories given.
    #[error("nothing to merge: give the shard directories (OUT/shard-*)")]
    Empty,
    /// A shard's file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// campaign.json is not a manifest.
    #[error("{path}: not a campaign manifest: {message}")]
    Manifest {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// An output that is not a shard.
    #[error("{dir} is not a shard (its campaign.json has no `shard`): merge only `--shard i/n` outputs")]
    NotAShard {
        /// The directory.
        dir: PathBuf,
    },
    /// Shards of different kinds of campaign.
    #[error("{a} is a shard of a {ka} campaign but {b} of a {kb} campaign: merge shards of one campaign")]
    DifferentKinds {
        /// One directory.
        a: PathBuf,
        /// Its kind.
        ka: &'static str,
        /// The other.
        b: PathBuf,
        /// Its kind.
        kb: &'static str,
    },
    /// Shards of different campaigns.
    #[error("{a} and {b} are shards of different campaigns (digest {da:.12}… vs {db:.12}…): merge shards of one campaign run with the same file and --trials")]
    DifferentCampaigns {
        /// One directory.
        a: PathBuf,
        /// The other.
        b: PathBuf,
        /// The first's digest.
        da: String,
        /// The second's digest.
        db: String,
    },
    /// Shards split the campaign differently.
    #[error("{a} is shard {ia}/{na} but {b} is shard {ib}/{nb}: all shards must use the same n")]
    DifferentCounts {
        /// One directory.
        a: PathBuf,
        /// Its index.
        ia: u64,
        /// Its count.
        na: u64,
        /// The other.
        b: PathBuf,
        /// Its index.
        ib: u64,
        /// Its count.
        nb: u64,
    },
    /// A shard was given twice.
    #[error("shard {i}/{n} is given twice: {a} and {b}")]
    Duplicate {
        /// Index.
        i: u64,
        /// Count.
        n: u64,
        /// One directory.
        a: PathBuf,
        /// The other.
        b: PathBuf,
    },
    /// Shards are missing.
    #[error("shards {missing:?} of {n} are missing: run them (`--shard i/{n}`) and merge all {n}")]
    Missing {
        /// The missing indices.
        missing: Vec<u64>,
        /// Count.
        n: u64,
    },
    /// A shard does not hold the trials it should.
    #[error("{dir}: {message} (an interrupted or altered shard: rerun it)")]
    Incomplete {
        /// The directory.
        dir: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// `--out` is one of the shards.
    #[error("`--out` {out} is the shard {dir}: the merge would overwrite it; give another directory")]
    OutIsInput {
        /// The output directory.
        out: PathBuf,
        /// The shard it is.
        dir: PathBuf,
    },
    /// A shard's campaign.json lacks what merge checks its trials against.
    #[error("{dir}/campaign.json has no {what}: it was written before merge checked every line, or by a run that did not finish; rerun the shard")]
    Unsealed {
        /// The directory.
        dir: PathBuf,
        /// What is missing.
        what: &'static str,
    },
    /// A trial line is not what the campaign draws for its index.
    #[error("{dir}/trials.jsonl line {line} (trial {index}): `{field}` is {found}, but the campaign draws {expected} for trial {index}: an edited or foreign line; rerun the shard")]
    Line {
        /// The shard directory.
        dir: PathBuf,
        /// 1-based line number.
        line: usize,
        /// The trial index the line states.
        index: u64,
        /// The field (dotted path into the line).
        field: String,
        /// Its value in the line.
        found: String,
        /// The plan's value.
        expected: String,
    },
    /// trials.jsonl is not the file campaign.json was sealed with.
    #[error("{dir}/trials.jsonl has SHA-256 {found:.16}…, but its campaign.json was written for one with {recorded:.16}…: the file was changed after the run (every line's index, level, seed and dispersion match the campaign, so a metric, status or reason was edited), or the shard's run died between the two files; rerun the shard")]
    Seal {
        /// The shard directory.
        dir: PathBuf,
        /// The file's digest.
        found: String,
        /// The manifest's.
        recorded: String,
    },
}
