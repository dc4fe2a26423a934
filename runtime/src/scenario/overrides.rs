//! `--set section.key=value` overrides: parsed from the command line and
//! applied to the scenario's TOML document *before* it is deserialised, so an
//! override is checked exactly like the file (unknown keys, types, ranges).

use std::fmt;

/// One `--set section.key=value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Dotted key path, e.g. `["controller", "horizon"]`.
    pub path: Vec<String>,
    /// The value as a TOML value (`10`, `"lqr"`, `[1.0, 2.0, 3.0]`).
    pub value: toml::Value,
    /// The value as the user wrote it.
    pub text: String,
}

impl Override {
    /// The dotted key, `controller.horizon`.
    pub fn key(&self) -> String {
        self.path.join(".")
    }

    /// Parse `section.key=value`. The value is read as a TOML value; a bare
    /// word that is not one (`lqr`, `mems`) is taken as a string, so quotes
    /// are only needed where a string looks like a number.
    pub fn parse(arg: &str) -> Result<Self, String> {
        let usage = || format!("`--set {arg}`: expected section.key=value, e.g. `--set controller.horizon=50`");
        let (key, text) = arg.split_once('=').ok_or_else(usage)?;
        let (key, text) = (key.trim(), text.trim());
        let path: Vec<String> = key.split('.').map(|s| s.trim().to_string()).collect();
        if text.is_empty()
            || text.contains(['\n', '\r'])
            || path.iter().any(|p| p.is_empty() || !p.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'))
        {
            return Err(usage());
        }
        let value = parse_value(text).ok_or_else(|| format!("`--set {arg}`: `{text}` is not a TOML value"))?;
        Ok(Self { path, value, text: text.to_string() })
    }
}

impl fmt::Display for Override {
    /// `controller.horizon=50`, as it would be given to `--set`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.key(), self.text)
    }
}

fn parse_value(text: &str) -> Option<toml::Value> {
    #[derive(serde::Deserialize)]
    struct Wrap {
        v: toml::Value,
    }
    match toml::from_str::<Wrap>(&format!("v = {text}")) {
        Ok(w) => Some(w.v),
        // A bare word: a string (an enum's variant name, an epoch without quotes is not one).
        Err(_) if text.chars().all(|c| c.is_ascii_alphanumeric() || "_-:".contains(c)) => {
            Some(toml::Value::String(text.to_string()))
        }
        Err(_) => None,
    }
}

/// Parse every `--set` argument; the first bad one is the error.
pub fn parse_overrides(args: &[String]) -> Result<Vec<Override>, String> {
    args.iter().map(|a| Override::parse(a)).collect()
}

/// Set every override in `doc` (later ones win). A section that the file
/// leaves out is created; a path through a value that is not a table is an
/// error naming the override.
pub fn apply_overrides(doc: &mut toml::Table, overrides: &[Override]) -> Result<(), String> {
    for o in overrides {
        let mut table = &mut *doc;
        let (last, sections) = o.path.split_last().expect("parse makes a non-empty path");
        for (depth, section) in sections.iter().enumerate() {
            let entry = table.entry(section.clone()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
            table = match entry {
                toml::Value::Table(t) => t,
                other => {
                    return Err(format!("`--set {o}`: `{}` is a {}, not a section", o.path[..=depth].join("."), other.type_str()))
                }
            };
        }
        table.insert(last.clone(), o.value.clone());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse_as_toml_with_bare_words_as_strings() {
        let o = Override::parse("controller.horizon=50").unwrap();
        assert_eq!(o.path, ["controller", "horizon"]);
        assert_eq!(o.value, toml::Value::Integer(50));
        assert_eq!(Override::parse("controller.kind=lqr").unwrap().value, toml::Value::String("lqr".into()));
        assert_eq!(Override::parse("clock.period_s=0.5").unwrap().value, toml::Value::Float(0.5));
        let arr = Override::parse("initial.rate_arcsec_s=[0.0, 0.0, 0.0]").unwrap();
        assert_eq!(arr.value.as_array().map(Vec::len), Some(3));
        assert_eq!(arr.to_string(), "initial.rate_arcsec_s=[0.0, 0.0, 0.0]");
        for bad in ["horizon", "controller.horizon=", ".x=1", "a..b=1", "a.b=[1,", "a.b=1\nname = 'x'"] {
            assert!(Override::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn overrides_create_sections_and_refuse_to_descend_into_values() {
        let mut doc: toml::Table = toml::from_str("name = \"x\"\n[clock]\nperiod_s = 1.0\n").unwrap();
        let set = parse_overrides(&["clock.period_s=0.5".into(), "telescope.noise.sigma_arcsec=0.1".into()]).unwrap();
        apply_overrides(&mut doc, &set).unwrap();
        assert_eq!(doc["clock"]["period_s"].as_float(), Some(0.5));
        assert_eq!(doc["telescope"]["noise"]["sigma_arcsec"].as_float(), Some(0.1));
        let e = apply_overrides(&mut doc, &parse_overrides(&["name.x=1".into()]).unwrap()).unwrap_err();
        assert!(e.contains("`name` is a string"), "{e}");
    }
}
