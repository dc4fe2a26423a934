//! `--trial K` reruns one trial of a campaign that already ran: the trial
//! count per level decides which seed and level trial K is, so it must be
//! the campaign's. The campaign's campaign.json (in the output directory)
//! records it; a rerun without `--trials` takes it from there, and one whose
//! `--trials` differs is refused.

use super::super::CommandError;
use crate::campaign::{Manifest, Plan};
use crate::scenario::Override;
use std::path::Path;

/// The plan trial K of the campaign in `root` belongs to: `plan` (loaded
/// with `--trials`, else the file's count) when `root` holds no
/// campaign.json of this campaign or records the same count; reloaded with
/// the recorded count when `--trials` was not given; refused (exit 2) when
/// `--trials` contradicts it. The flag says whether `root` holds the
/// campaign's own outputs (the rerun must then not replace its trials.jsonl).
pub(super) fn plan_of_trial(
    plan: Plan,
    root: &Path,
    file: &Path,
    trials: Option<u64>,
    overrides: &[Override],
) -> Result<(Plan, bool), CommandError> {
    let path = root.join("campaign.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        eprintln!(
            "note: no campaign.json in {}: trial numbers follow {} trials per level ({}); give `--out` the campaign's output directory to check them against what it ran",
            root.display(),
            plan.trials_per_level,
            if trials.is_some() { "`--trials`" } else { "the file's trials_per_level" }
        );
        return Ok((plan, false));
    };
    let m: Manifest = serde_json::from_str(&text)
        .map_err(|e| CommandError::Usage(format!("{}: not a campaign's campaign.json: {e}", path.display())))?;
    if m.campaign != plan.file.name {
        return Err(CommandError::Usage(format!(
            "{} is campaign \"{}\", not \"{}\": give `--out` the directory of this campaign's run (or a new one)",
            path.display(),
            m.campaign,
            plan.file.name
        )));
    }
    let Some(recorded) = m.plan.as_ref().map(|p| p.trials_per_level) else { return Ok((plan, true)) };
    let plan = match trials {
        Some(n) if n != recorded => {
            return Err(CommandError::Usage(format!(
                "`--trials {n}`: the campaign in {} ran {recorded} trials per level ({}), so its trial numbers are those of `--trials {recorded}`; \
                 give `--trials {recorded}` (or leave it out) to rerun one of its trials, or another `--out`",
                root.display(),
                path.display()
            )))
        }
        None if recorded != plan.trials_per_level => {
            eprintln!("note: {} records {recorded} trials per level: trial numbers are that campaign's", path.display());
            Plan::load_with(file, Some(recorded), overrides)?
        }
        _ => plan,
    };
    if plan.digest != m.digest {
        return Err(CommandError::Usage(format!(
            "{} was written by another version of this campaign (its file, base scenario or `--set` differ): \
             trial numbers would not be its trials; rerun with the same file and `--set`, or give another `--out`",
            path.display()
        )));
    }
    Ok((plan, true))
}
