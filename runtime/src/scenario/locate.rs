//! Where a key sits in a TOML text: line and column of a dotted key (for
//! validation errors, which know the key but not the text), and the key at a
//! byte offset (for deserialisation errors, which know the offset).

use std::ops::Range;
use toml_edit::{ImDocument, Item, TableLike};

/// Every key of a document with the spans of its key and its value.
pub struct KeyMap {
    text: String,
    entries: Vec<Entry>,
}

struct Entry {
    path: Vec<String>,
    key: Range<usize>,
    value: Range<usize>,
}

impl KeyMap {
    /// Index `text`; a text that does not parse has no keys.
    pub fn new(text: &str) -> Self {
        let mut entries = Vec::new();
        if let Ok(doc) = ImDocument::parse(text.to_string()) {
            walk(doc.as_table(), &mut Vec::new(), &mut entries);
        }
        Self { text: text.to_string(), entries }
    }

    /// 1-based line and column of `key` (dotted; `a.b[2]` names an array
    /// element), or None when the text does not have it.
    pub fn position(&self, key: &str) -> Option<(usize, usize)> {
        let path = split_key(key);
        let e = self.entries.iter().find(|e| e.path == path)?;
        let start = if path.last().is_some_and(|p| p.starts_with('[')) { e.value.start } else { e.key.start };
        Some(line_col(&self.text, start))
    }

    /// The dotted key whose key or value contains byte `offset` (the
    /// innermost), else the last key that starts before it.
    pub fn key_at(&self, offset: usize) -> Option<String> {
        let inside = |r: &Range<usize>| r.start <= offset && offset < r.end.max(r.start + 1);
        let best = self
            .entries
            .iter()
            .filter(|e| inside(&e.key) || inside(&e.value))
            .max_by_key(|e| e.path.len())
            .or_else(|| self.entries.iter().filter(|e| e.key.start <= offset).max_by_key(|e| e.key.start))?;
        Some(join_key(&best.path))
    }
}

fn walk(table: &dyn TableLike, prefix: &mut Vec<String>, out: &mut Vec<Entry>) {
    for (name, item) in table.iter() {
        let Some((key, _)) = table.get_key_value(name) else { continue };
        prefix.push(name.to_string());
        let key_span = key.span().unwrap_or(0..0);
        let value_span = item.span().unwrap_or(key_span.clone());
        out.push(Entry { path: prefix.clone(), key: key_span, value: value_span });
        if let Some(t) = item.as_table_like() {
            walk(t, prefix, out);
        } else if let Some(array) = item.as_array() {
            for (i, v) in array.iter().enumerate() {
                let span = v.span().unwrap_or(0..0);
                let mut path = prefix.clone();
                path.push(format!("[{i}]"));
                out.push(Entry { path, key: span.clone(), value: span });
            }
        } else if let Item::ArrayOfTables(_) = item {
            // Scenarios have no arrays of tables: nothing below to name.
        }
        prefix.pop();
    }
}

/// `a.b[2]` → `["a", "b", "[2]"]`.
fn split_key(key: &str) -> Vec<String> {
    let mut out = Vec::new();
    for part in key.split('.') {
        match part.find('[') {
            Some(i) => {
                out.push(part[..i].to_string());
                out.push(part[i..].to_string());
            }
            None => out.push(part.to_string()),
        }
    }
    out
}

fn join_key(path: &[String]) -> String {
    let mut s = String::new();
    for p in path {
        if !s.is_empty() && !p.starts_with('[') {
            s.push('.');
        }
        s.push_str(p);
    }
    s
}

/// 1-based line and column (in characters) of byte `offset`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name = \"x\"\n\n[clock]\nperiod_s = 100\n\n[telescope]\nnoise = { kind = \"direct\", sigma_arcsec = -1 }\n[initial]\nrate_arcsec_s = [0.1, 0.2, 0.3]\n";

    #[test]
    fn keys_are_found_at_their_line_and_column() {
        let m = KeyMap::new(TEXT);
        assert_eq!(m.position("clock.period_s"), Some((4, 1)));
        assert_eq!(m.position("telescope.noise.sigma_arcsec"), Some((7, 28)));
        assert_eq!(m.position("initial.rate_arcsec_s[2]"), Some((9, 28)));
        assert_eq!(m.position("clock.duration_s"), None);
    }

    #[test]
    fn an_offset_names_the_innermost_key() {
        let m = KeyMap::new(TEXT);
        let at = |needle: &str| TEXT.find(needle).unwrap();
        assert_eq!(m.key_at(at("100")).as_deref(), Some("clock.period_s"));
        assert_eq!(m.key_at(at("-1")).as_deref(), Some("telescope.noise.sigma_arcsec"));
        assert_eq!(m.key_at(at("0.2")).as_deref(), Some("initial.rate_arcsec_s[1]"));
    }
}
