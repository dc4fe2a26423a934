//! docs/scenario-keys.md cannot drift from the program: the part between
//! its `<!-- BEGIN GENERATED keys -->` and `<!-- END GENERATED keys -->`
//! markers is what `finepoint scenario --defaults` prints, cut at its
//! `[section]` lines into one heading and one TOML block per section, and
//! the test fails when the page differs. `FINEPOINT_BLESS=1 cargo test
//! --release --test scenario_keys_page` rewrites the generated part.
//!
//! The cut needs nothing of the output's format but its section lines, so
//! the page follows whatever `--defaults` prints. Independently of the
//! generator, every key of the key reference
//! (`finepoint_runtime::scenario::reference::KEYS`) must be on the page.

mod generated_doc;

use std::path::{Path, PathBuf};
use std::process::Command;

fn page_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scenario-keys.md")
}

fn defaults() -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_finepoint")).args(["scenario", "--defaults"]).output().unwrap();
    assert!(o.status.success(), "scenario --defaults: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).expect("--defaults prints UTF-8")
}

/// A `[section]` or `[[array]]` header line: its name.
fn section_name(line: &str) -> Option<&str> {
    let t = line.trim();
    let inner = t.strip_prefix("[[").and_then(|s| s.strip_suffix("]]")).or_else(|| t.strip_prefix('[')?.strip_suffix(']'))?;
    (!inner.is_empty() && !inner.contains(['=', '"', ' '])).then_some(inner)
}

/// The heading of the keys before the first section.
const TOP: &str = "Top-level keys";

/// GitHub's anchor of the heading `` `[name]` ``: lower case, only letters,
/// digits, `-` and `_` kept.
fn anchor(section: &str) -> String {
    section.chars().flat_map(char::to_lowercase).filter(|c| c.is_alphanumeric() || *c == '-' || *c == '_').collect()
}

/// The generated Markdown: a list of the sections, then per section a
/// heading and its lines of `defaults` verbatim in a TOML block.
fn render(defaults: &str) -> String {
    let mut blocks: Vec<(String, Vec<&str>)> = vec![(TOP.to_string(), Vec::new())];
    for line in defaults.lines() {
        match section_name(line) {
            Some(name) => blocks.push((format!("[{name}]"), vec![line])),
            None => blocks.last_mut().unwrap().1.push(line),
        }
    }
    let mut out = String::from("Sections: ");
    let names: Vec<String> = blocks.iter().skip(1).map(|(name, _)| format!("[`{name}`](#{})", anchor(name))).collect();
    out += &names.join(", ");
    out += "\n";
    for (name, lines) in &blocks {
        let mut lines = lines.clone();
        while lines.last().is_some_and(|l| l.trim().is_empty()) {
            lines.pop();
        }
        while lines.first().is_some_and(|l| l.trim().is_empty()) {
            lines.remove(0);
        }
        if lines.is_empty() {
            continue;
        }
        let heading = if name == TOP { name.clone() } else { format!("`{name}`") };
        out += &format!("\n## {heading}\n\n```toml\n");
        for l in lines {
            out += l;
            out += "\n";
        }
        out += "```\n";
    }
    out
}

#[test]
fn the_page_is_what_defaults_prints() {
    generated_doc::check_page(&page_path(), &[("keys", render(&defaults()))], "scenario_keys_page");
}

#[test]
fn every_key_of_the_reference_is_on_the_page() {
    let page = std::fs::read_to_string(page_path()).unwrap();
    let missing: Vec<&str> = finepoint_runtime::scenario::reference::KEYS
        .iter()
        .map(|d| d.key)
        .filter(|key| {
            // `section.name` is written `name = …` under `[section]`; a key of
            // an inline table (`telescope.noise.kind`) as `noise.kind`.
            let name = key.split_once('.').map_or(*key, |(_, rest)| rest);
            let leaf = name.rsplit('.').next().unwrap();
            !page.contains(name) && !page.contains(&format!("{leaf} ="))
        })
        .collect();
    assert!(missing.is_empty(), "keys of the reference missing from docs/scenario-keys.md: {missing:?}");
}

#[test]
fn the_cut_follows_section_lines_only() {
    let text = "# head\nname = \"x\"\n\n[clock]\n# doc [s]\nperiod_s = 1.0\n\n[actuator.wheels]\n# a = [1, 2]\n";
    let out = render(text);
    assert!(out.starts_with("Sections: [`[clock]`](#clock), [`[actuator.wheels]`](#actuatorwheels)\n"), "{out}");
    assert!(out.contains("## Top-level keys\n\n```toml\n# head\nname = \"x\"\n```\n"), "{out}");
    assert!(out.contains("## `[clock]`\n\n```toml\n[clock]\n# doc [s]\nperiod_s = 1.0\n```\n"), "{out}");
    assert!(out.contains("```toml\n[actuator.wheels]\n# a = [1, 2]\n```\n"), "{out}");
    // An array value or a comment in brackets is not a section line.
    assert_eq!(section_name("# [s]"), None);
    assert_eq!(section_name("x = [1]"), None);
    assert_eq!(section_name("[[sweep]]"), Some("sweep"));
}
