//! Reading a scenario file: every failure names the file, the line and
//! column of the key as the user wrote it (or the `--set` that set it), the
//! value, and what is allowed with its unit.

use super::locate::KeyMap;
use super::overrides::{apply_overrides, Override};
use super::plausible::{inapplicable, warnings};
use super::reference::unit_of;
use super::Scenario;
use finepoint_plant::validate::ConfigError;
use std::path::{Path, PathBuf};

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The TOML is malformed, has an unknown key or a value of the wrong type.
    #[error("{path}{at}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// Where: `:line:column`, ` (--set key=value)`, or empty.
        at: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A value is out of range.
    #[error("{path}{at}: {source}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Where: `:line:column`, ` (--set key=value)`, or ` (not in the file: the default)`.
        at: String,
        /// The rejected key, value and allowed range (with its unit).
        source: ConfigError,
    },
    /// A `--set` that cannot be applied.
    #[error("{0}")]
    Override(String),
}

/// Read, parse and validate a scenario file.
pub fn load_scenario(path: &Path) -> Result<Scenario, ScenarioError> {
    load_scenario_with(path, &[])
}

/// Read a scenario file, apply `overrides` (`--set`), parse and validate;
/// print a warning to stderr for each value that is allowed but unlikely
/// for its unit.
pub fn load_scenario_with(path: &Path, overrides: &[Override]) -> Result<Scenario, ScenarioError> {
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read { path: path.to_path_buf(), source })?;
    let scn = parse_scenario_with(&text, path, overrides)?;
    let keys = KeyMap::new(&text);
    if let Some(v) = scn.controller.solve_time_fraction {
        let key = "controller.solve_time_fraction";
        let source = ConfigError::new(
            key,
            v,
            "no key any more: a paced solve's budget is the time from its start to its command's deadline less \
             timing.publish_margin_s (docs/real-time.md); remove it, or cap every solve with controller.solve_time_limit_s",
        );
        return Err(ScenarioError::Invalid { path: path.to_path_buf(), at: where_is(&keys, overrides, key, false), source });
    }
    let resolved = resolve_table(&text, path, overrides)?;
    let wheels = super::wheel_size::warnings(&scn, &resolved);
    for w in warnings(&scn).into_iter().chain(inapplicable(&scn, &resolved)).chain(wheels) {
        let at = where_is(&keys, overrides, &w.key, false);
        eprintln!("warning: {}{at}: {}", path.display(), w.message);
    }
    Ok(scn)
}

/// Parse and validate scenario text that came from `path`.
pub fn parse_scenario(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
    parse_scenario_with(text, path, &[])
}

/// The file's TOML with `overrides` applied (what is deserialised).
pub fn resolve_table(text: &str, path: &Path, overrides: &[Override]) -> Result<toml::Table, ScenarioError> {
    let mut table: toml::Table = toml::from_str(text).map_err(|e| ScenarioError::Parse {
        path: path.to_path_buf(),
        at: String::new(),
        message: e.to_string().trim_end().to_string(),
    })?;
    apply_overrides(&mut table, overrides).map_err(ScenarioError::Override)?;
    if !overrides.is_empty() {
        let mut recorded: Vec<toml::Value> = match table.get("overrides") {
            Some(toml::Value::Array(a)) => a.clone(),
            _ => Vec::new(),
        };
        recorded.extend(overrides.iter().map(|o| toml::Value::String(o.to_string())));
        table.insert("overrides".into(), toml::Value::Array(recorded));
    }
    Ok(table)
}

/// Parse scenario text that came from `path`, apply `overrides` and validate.
pub fn parse_scenario_with(text: &str, path: &Path, overrides: &[Override]) -> Result<Scenario, ScenarioError> {
    let table = resolve_table(text, path, overrides)?;
    let keys = KeyMap::new(text);
    // Deserialise from text so that errors carry a position: the file's own
    // text when nothing is overridden, else the resolved table's.
    let resolved;
    let source = if overrides.is_empty() {
        text
    } else {
        resolved = toml::to_string(&table).map_err(|e| ScenarioError::Override(format!("cannot apply --set: {e}")))?;
        resolved.as_str()
    };
    let scenario: Scenario = toml::from_str(source).map_err(|e| {
        let key = e.span().and_then(|s| KeyMap::new(source).key_at(s.start)).map(|k| refine(&k, e.message()));
        match key {
            Some(key) => {
                let unit = unit_of(&key).map(|u| format!(" (a value in {u})")).unwrap_or_default();
                ScenarioError::Parse {
                    path: path.to_path_buf(),
                    at: where_is(&keys, overrides, &key, false),
                    message: format!("`{key}`: {}{unit}", e.message().trim_end()),
                }
            }
            None => ScenarioError::Parse {
                path: path.to_path_buf(),
                at: String::new(),
                message: e.to_string().trim_end().to_string(),
            },
        }
    })?;
    scenario.validate().map_err(|mut source| {
        if let Some(u) = unit_of(&source.key) {
            if source.allowed.starts_with("a finite number") {
                source.allowed = format!("{} {u}", source.allowed);
            }
        }
        ScenarioError::Invalid { path: path.to_path_buf(), at: where_is(&keys, overrides, &source.key, true), source }
    })?;
    Ok(scenario)
}

/// serde names an unknown field of an inline table only in its message
/// (the span covers the table): name the field itself.
fn refine(key: &str, message: &str) -> String {
    match message.strip_prefix("unknown field `").and_then(|m| m.split_once('`')) {
        Some((field, _)) if !key.ends_with(&format!(".{field}")) && key != field => format!("{key}.{field}"),
        _ => key.to_string(),
    }
}

/// Where `key` was set: the last `--set` naming it or a table above it,
/// else its line and column in the file, else (for validation errors) that
/// the value is the default.
fn where_is(keys: &KeyMap, overrides: &[Override], key: &str, say_default: bool) -> String {
    let base = key.split('[').next().unwrap_or(key);
    if let Some(o) = overrides.iter().rev().find(|o| {
        let k = o.key();
        base == k || base.starts_with(&format!("{k}."))
    }) {
        return format!(" (--set {o})");
    }
    match keys.position(key).or_else(|| keys.position(base)) {
        Some((line, col)) => format!(":{line}:{col}"),
        None if say_default => " (not in the file: its default)".into(),
        None => String::new(),
    }
}
