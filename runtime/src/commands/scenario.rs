//! `finepoint scenario --defaults` and `finepoint scenario --resolve FILE
//! [--set key=value]…`: a complete scenario, every key with its value, unit
//! and one-line doc.

use super::CommandError;
use crate::scenario::reference::{annotated_toml, default_scenario};
use crate::scenario::{load_scenario_with, Override};
use std::path::Path;

/// Every key at its default (required keys at an example), as TOML.
pub fn defaults_text() -> String {
    annotated_toml(
        &default_scenario(),
        "finepoint scenario --defaults: every scenario key, its default, unit and meaning.\n\
         Required keys hold an example; optional keys are commented out with one.",
    )
}

/// What `path` with `overrides` resolves to, as TOML (every key).
pub fn resolve_text(path: &Path, overrides: &[Override]) -> Result<String, CommandError> {
    let scn = load_scenario_with(path, overrides)?;
    let set: String = overrides.iter().map(|o| format!(" --set {o}")).collect();
    Ok(annotated_toml(&scn, &format!("finepoint scenario --resolve {}{set}", path.display())))
}

/// Print [`defaults_text`] or [`resolve_text`].
pub fn run(resolve: Option<&Path>, overrides: &[Override]) -> Result<(), CommandError> {
    let text = match resolve {
        Some(path) => resolve_text(path, overrides)?,
        None if overrides.is_empty() => defaults_text(),
        None => return Err(CommandError::Usage("`--set` needs `--resolve FILE`".into())),
    };
    print!("{text}");
    Ok(())
}
