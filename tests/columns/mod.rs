//! Column documentation of the CSV files finepoint writes: each file has a
//! table in docs/csv-columns.md opened by `<!-- columns: NAME.csv -->`, one row per column,
//! its first cell the column name in backticks (`name_0..2` stands for
//! `name_0`, `name_1`, `name_2`), then unit and meaning. To document another
//! file (trajectory.csv), add its table to docs/csv-columns.md and one
//! `assert_documented("trajectory.csv", &header)` call.
#![allow(dead_code)]

use std::path::Path;

/// The columns docs/csv-columns.md documents for `file`, in order, patterns expanded.
pub fn documented(file: &str) -> Vec<String> {
    let page = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/csv-columns.md")).unwrap();
    let marker = format!("<!-- columns: {file} -->");
    let start = page.find(&marker).unwrap_or_else(|| panic!("docs/csv-columns.md has no {marker}"));
    let mut out = Vec::new();
    for line in page[start + marker.len()..].lines().skip_while(|l| l.trim().is_empty()) {
        let Some(row) = line.trim().strip_prefix('|') else { break };
        let cell = row.split('|').next().unwrap().trim();
        let Some(name) = cell.strip_prefix('`').and_then(|c| c.strip_suffix('`')) else { continue };
        out.extend(expand(name));
    }
    out
}

/// `q_bn_0..3` → `q_bn_0` … `q_bn_3`; anything else as is.
fn expand(name: &str) -> Vec<String> {
    if let Some((stem, range)) = name.rsplit_once('_') {
        if let Some((a, b)) = range.split_once("..") {
            if let (Ok(a), Ok(b)) = (a.parse::<usize>(), b.parse::<usize>()) {
                return (a..=b).map(|i| format!("{stem}_{i}")).collect();
            }
        }
    }
    vec![name.to_string()]
}

/// The header row of a CSV text (skipping leading `#` comment lines).
pub fn header(csv_text: &str) -> Vec<String> {
    let line = csv_text.lines().find(|l| !l.starts_with('#')).expect("a header line");
    line.split(',').map(|s| s.trim().to_string()).collect()
}

/// Assert that docs/csv-columns.md documents exactly the columns `written`, in order.
pub fn assert_documented(file: &str, written: &[String]) {
    let doc = documented(file);
    let missing: Vec<_> = written.iter().filter(|c| !doc.contains(c)).collect();
    let stale: Vec<_> = doc.iter().filter(|c| !written.contains(c)).collect();
    assert!(
        missing.is_empty() && stale.is_empty(),
        "{file}: undocumented columns {missing:?}, documented but not written {stale:?}"
    );
    assert_eq!(doc, written, "{file}: docs/csv-columns.md's order differs from the file's");
}
