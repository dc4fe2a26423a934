//! The scenario reference: every key with its unit and a one-line doc, the
//! section → type map, and `finepoint scenario --defaults` (keys and default
//! values come from serialising the types; a test keeps this table and the
//! types in step, key for key).

use super::Scenario;

mod keys;

pub use keys::{KeyDoc, Presence, KEYS, SECTIONS};

/// The documentation of `key` (dotted; an array index `[i]` is ignored).
pub fn key_doc(key: &str) -> Option<&'static KeyDoc> {
    let base = key.split('[').next().unwrap_or(key);
    KEYS.iter().find(|d| d.key == base)
}

/// The unit of `key`, if it has one.
pub fn unit_of(key: &str) -> Option<&'static str> {
    key_doc(key).map(|d| d.unit).filter(|u| !u.is_empty() && *u != "UTC")
}

/// The scenario `--defaults` describes: the required keys at their examples,
/// everything else at its default.
pub fn default_scenario() -> Scenario {
    let text: String = KEYS
        .iter()
        .filter_map(|d| match d.presence {
            Presence::Required(v) => Some(format!("{} = {v}\n", d.key)),
            _ => None,
        })
        .collect();
    toml::from_str(&text).expect("the required keys' examples make a scenario")
}

/// A complete scenario TOML: every key with its value in `scn` (absent
/// optional keys and other variants commented out with an example), its
/// unit and a one-line doc.
pub fn annotated_toml(scn: &Scenario, heading: &str) -> String {
    let value = toml::Table::try_from(scn).expect("a scenario serialises");
    let mut out = String::new();
    for line in heading.lines() {
        out.push_str(&format!("# {line}\n"));
    }
    let mut section = "";
    for d in KEYS {
        let (sec, name) = d.key.split_once('.').unwrap_or(("", d.key));
        // Keys of a table inside a section (telescope.noise) are written as
        // one inline table, documented key by key above it.
        let (sec, name, inner) = match name.split_once('.') {
            Some((t, rest)) => (sec, t, Some(rest)),
            None => (sec, name, None),
        };
        if sec != section {
            out.push_str(&format!("\n[{sec}]\n"));
            section = sec;
        }
        let table = if sec.is_empty() { Some(&value) } else { value.get(sec).and_then(|v| v.as_table()) };
        let current = table.and_then(|t| t.get(name));
        let unit = if d.unit.is_empty() { String::new() } else { format!(" [{}]", d.unit) };
        let label = match inner {
            Some(i) => format!("{name}.{i}"),
            None => name.to_string(),
        };
        let written = match (inner, current) {
            (None, Some(v)) => Some(v.clone()),
            (Some(i), Some(v)) => v.get(i).cloned(),
            _ => None,
        };
        match (written, d.presence) {
            (Some(_), _) if inner.is_some() => out.push_str(&format!("# {label}{unit}: {}\n", d.doc)),
            (Some(v), Presence::Required(_)) => out.push_str(&format!("# {}{unit} (required)\n{name} = {v}\n", d.doc)),
            (Some(v), _) => out.push_str(&format!("# {}{unit}\n{name} = {v}\n", d.doc)),
            (None, Presence::Optional(ex)) => out.push_str(&format!("# {}{unit} (optional)\n# {label} = {ex}\n", d.doc)),
            (None, Presence::Variant(table)) => out.push_str(&format!("# {label}{unit}: {} (e.g. {name} = {table})\n", d.doc)),
            (None, _) => out.push_str(&format!("# {label}{unit}: {} (not set)\n", d.doc)),
        }
        // Write an inline table once, after the docs of its last key.
        if inner.is_some() {
            let last_of_table =
                KEYS.iter().rev().find(|e| e.key.starts_with(&format!("{sec}.{name}."))).is_some_and(|e| e.key == d.key);
            if last_of_table {
                if let Some(v) = current {
                    out.push_str(&format!("{name} = {v}\n"));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{parse_scenario_with, Override};
    use std::collections::BTreeSet;
    use std::path::Path;

    /// Every leaf key of a serialised scenario (tables flattened, arrays kept whole).
    fn leaf_keys(prefix: &str, t: &toml::Table, out: &mut BTreeSet<String>) {
        for (k, v) in t {
            let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
            match v {
                toml::Value::Table(inner) => leaf_keys(&key, inner, out),
                _ => {
                    out.insert(key);
                }
            }
        }
    }

    fn keys_of(scn: &Scenario) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        leaf_keys("", &toml::Table::try_from(scn).unwrap(), &mut out);
        out
    }

    #[test]
    fn the_table_names_every_key_of_the_types_and_no_other() {
        // The default scenario, then every optional key set to its example
        // (each accepted by the parser, so each exists in the types), then
        // the other variant of each tagged table.
        let mut all = keys_of(&default_scenario());
        let base = toml::to_string(&default_scenario()).unwrap();
        // The wheels' optional keys need the wheels they configure (a
        // magnetorquer is refused with the ideal torquer) and a plant step
        // that resolves them.
        let mut optional: Vec<Override> = ["actuator.kind=\"reaction_wheels\"", "clock.plant_step_s=0.001"]
            .iter()
            .map(|o| Override::parse(o).unwrap())
            .collect();
        for d in KEYS {
            match d.presence {
                // The ideal torquer's own limit is refused with the wheels.
                Presence::Optional(ex) if d.key == "actuator.torque_limit_nm" => {
                    let set = [Override::parse(&format!("{}={ex}", d.key)).unwrap()];
                    let scn = parse_scenario_with(&base, Path::new("t.toml"), &set).map_err(|e| e.to_string()).unwrap();
                    all.extend(keys_of(&scn));
                }
                Presence::Optional(ex) => optional.push(Override::parse(&format!("{}={ex}", d.key)).unwrap()),
                Presence::Variant(table) => {
                    let parent = d.key.rsplit_once('.').unwrap().0;
                    let set = [Override::parse(&format!("{parent}={table}")).unwrap()];
                    let scn = parse_scenario_with(&base, Path::new("t.toml"), &set).map_err(|e| e.to_string()).unwrap();
                    all.extend(keys_of(&scn));
                }
                _ => {}
            }
        }
        let scn = parse_scenario_with(&base, Path::new("t.toml"), &optional).map_err(|e| e.to_string()).unwrap();
        all.extend(keys_of(&scn));
        all.remove("overrides");
        let documented: BTreeSet<String> = KEYS.iter().map(|d| d.key.to_string()).filter(|k| k != "overrides").collect();
        let undocumented: Vec<_> = all.difference(&documented).collect();
        let unknown: Vec<_> = documented.difference(&all).collect();
        assert!(undocumented.is_empty(), "keys of Scenario missing from KEYS: {undocumented:?}");
        assert!(unknown.is_empty(), "KEYS names keys Scenario does not have: {unknown:?}");
        // Every section of the types is in SECTIONS.
        let sections: BTreeSet<&str> = KEYS.iter().filter_map(|d| d.key.split_once('.').map(|s| s.0)).collect();
        let listed: BTreeSet<&str> = SECTIONS.iter().map(|s| s.0).collect();
        assert_eq!(sections, listed);
    }

    #[test]
    fn the_printed_defaults_parse_back_to_the_default_scenario() {
        let text = annotated_toml(&default_scenario(), "defaults");
        let back = parse_scenario_with(&text, Path::new("defaults.toml"), &[]).map_err(|e| e.to_string()).unwrap();
        assert_eq!(back, default_scenario());
        // Every documented key is printed: as a live key or commented out.
        for d in KEYS {
            let name = d.key.rsplit('.').next().unwrap();
            assert!(text.contains(name), "{} missing from --defaults", d.key);
        }
        assert!(text.contains("period_s = 1.0"), "{text}");
        assert!(text.contains("# control period (one tick); the telescope's sample rate is 1/period [s]"), "{text}");
    }
}
