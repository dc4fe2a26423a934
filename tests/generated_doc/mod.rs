//! Generated sections of a Markdown page: the text between
//! `<!-- BEGIN GENERATED name -->` and `<!-- END GENERATED name -->` is
//! produced by a test from the code; the test fails when the page differs
//! and rewrites the sections under `FINEPOINT_BLESS=1`.
#![allow(dead_code)]

use std::path::Path;

/// `doc` with every section replaced by its fresh text; Err names a
/// section whose markers are missing.
pub fn regenerate(doc: &str, sections: &[(&str, String)]) -> Result<String, String> {
    let mut out = doc.to_string();
    for (name, body) in sections {
        let begin = format!("<!-- BEGIN GENERATED {name} -->\n");
        let end = format!("<!-- END GENERATED {name} -->");
        let b = out.find(&begin).ok_or_else(|| format!("no `{}` marker", begin.trim()))? + begin.len();
        let e = out[b..].find(&end).ok_or_else(|| format!("no `{end}` marker"))? + b;
        out.replace_range(b..e, body);
    }
    Ok(out)
}

/// Check (or, under `FINEPOINT_BLESS`, rewrite) the generated sections of
/// the page at `path`; `test` names the test to bless with.
pub fn check_page(path: &Path, sections: &[(&str, String)], test: &str) {
    let name = path.display();
    let doc = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{name}: {e}"));
    let fresh = regenerate(&doc, sections).unwrap_or_else(|e| panic!("{name}: {e}"));
    if std::env::var_os("FINEPOINT_BLESS").is_some() {
        std::fs::write(path, &fresh).unwrap();
        return;
    }
    if fresh != doc {
        let line =
            doc.lines().zip(fresh.lines()).position(|(a, b)| a != b).unwrap_or(doc.lines().count().min(fresh.lines().count()));
        panic!(
            "{name} differs from the code at line {}:\n  doc:  {:?}\n  code: {:?}\nrun `FINEPOINT_BLESS=1 cargo test --release --test {test}` and review the diff",
            line + 1,
            doc.lines().nth(line).unwrap_or(""),
            fresh.lines().nth(line).unwrap_or("")
        );
    }
}
