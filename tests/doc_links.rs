//! The user's guide holds together: every relative link in README.md and
//! docs/**/*.md resolves to a file of the repository, a `#anchor` to a
//! heading of the page it names (GitHub's slug rules), and no page links
//! outside the repository or names the developers' own documents, which
//! are not in a clone.
//!
//! Links are read from Markdown text outside code (fenced blocks and inline
//! code are skipped): inline `[text](target)`, images `![alt](target)` and
//! reference definitions `[label]: target`. `http:`, `https:` and `mailto:`
//! targets are not checked (no network in tests).

use std::collections::BTreeSet;
use std::path::{Component, Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every .md file under docs/, sorted.
fn pages() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "md") {
                out.push(path);
            }
        }
    }
    let mut out = vec![root().join("README.md")];
    walk(&root().join("docs"), &mut out);
    out.sort();
    out
}

/// The page's text with fenced code blocks and inline code blanked out
/// (replaced by spaces, so line numbers stay).
fn prose(text: &str) -> Vec<String> {
    let mut fenced = false;
    text.lines()
        .map(|line| {
            if line.trim_start().starts_with("```") {
                fenced = !fenced;
                return String::new();
            }
            if fenced {
                return String::new();
            }
            let mut out = String::new();
            let mut code = false;
            for c in line.chars() {
                if c == '`' {
                    code = !code;
                    out.push(' ');
                } else {
                    out.push(if code { ' ' } else { c });
                }
            }
            out
        })
        .collect()
}

/// The link targets of one line of prose.
fn targets(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    // Inline links and images: `](target)` or `](target "title")`.
    let mut rest = line;
    while let Some(i) = rest.find("](") {
        let after = &rest[i + 2..];
        let Some(end) = after.find(')') else { break };
        let target = after[..end].split_whitespace().next().unwrap_or("");
        out.push(target.trim_matches(['<', '>']).to_string());
        rest = &after[end..];
    }
    // Reference definitions: `[label]: target` at the start of a line.
    let t = line.trim_start();
    if t.starts_with('[') && !t.starts_with("[^") {
        if let Some(i) = t.find("]:") {
            if let Some(target) = t[i + 2..].split_whitespace().next() {
                out.push(target.to_string());
            }
        }
    }
    out
}

/// GitHub's anchor for a heading: lower case, every character that is not a
/// letter, digit, space, `-` or `_` dropped, spaces turned into `-`
/// (formatting marks removed first; link text kept, its target dropped).
pub fn slug(heading: &str) -> String {
    let mut text = String::new();
    let mut rest = heading;
    // `[text](target)` → text
    while let Some(i) = rest.find('[') {
        text.push_str(&rest[..i]);
        let after = &rest[i + 1..];
        match (after.find("]("), after.find(')')) {
            (Some(close), Some(end)) if close < end => {
                text.push_str(&after[..close]);
                rest = &after[end + 1..];
            }
            _ => {
                text.push('[');
                rest = after;
            }
        }
    }
    text.push_str(rest);
    text.chars()
        .flat_map(char::to_lowercase)
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// Every anchor of a page: its headings' slugs, a repeated slug numbered
/// `-1`, `-2`, … as GitHub does.
fn anchors(text: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let hashes = line.chars().take_while(|c| *c == '#').count();
        if !(1..=6).contains(&hashes) || !line[hashes..].starts_with(' ') {
            continue;
        }
        let base = slug(line[hashes..].trim().trim_end_matches('#').trim());
        let mut anchor = base.clone();
        let mut n = 0;
        while seen.contains(&anchor) {
            n += 1;
            anchor = format!("{base}-{n}");
        }
        seen.insert(anchor);
    }
    seen
}

/// `path` with `.` and `..` folded, or None when it climbs above the root.
fn normalise(path: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            Component::Normal(p) => out.push(p),
            _ => return None,
        }
    }
    Some(out)
}

/// Every problem with the links of `page` (relative to the root), one line each.
fn problems_of(page: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(page).unwrap();
    let rel = page.strip_prefix(root()).unwrap().to_path_buf();
    let dir = rel.parent().unwrap_or(Path::new("")).to_path_buf();
    let mut out = Vec::new();
    for name in ["DESIGN.md", "PHYSICS.md", "../shared"] {
        if let Some(n) = text.lines().position(|l| l.contains(name)) {
            out.push(format!("{}:{}: names {name}, which is not in the repository", rel.display(), n + 1));
        }
    }
    for (n, line) in prose(&text).iter().enumerate() {
        for target in targets(line) {
            let at = format!("{}:{}: `{target}`", rel.display(), n + 1);
            if target.is_empty() {
                out.push(format!("{at}: an empty link"));
                continue;
            }
            if ["http://", "https://", "mailto:"].iter().any(|s| target.starts_with(s)) {
                continue;
            }
            if target.contains("://") || target.starts_with('/') {
                out.push(format!("{at}: not a relative link"));
                continue;
            }
            let (file, anchor) = match target.split_once('#') {
                Some((f, a)) => (f, Some(a)),
                None => (target.as_str(), None),
            };
            let linked = if file.is_empty() { Some(rel.clone()) } else { normalise(&dir.join(file)) };
            let Some(linked) = linked else {
                out.push(format!("{at}: leads out of the repository"));
                continue;
            };
            let full = root().join(&linked);
            if !full.exists() {
                out.push(format!("{at}: no such file {}", linked.display()));
                continue;
            }
            if let Some(anchor) = anchor {
                if full.is_dir() || full.extension().is_none_or(|e| e != "md") {
                    out.push(format!("{at}: an anchor into a file that is not Markdown"));
                } else if !anchors(&std::fs::read_to_string(&full).unwrap()).contains(anchor) {
                    out.push(format!("{at}: {} has no heading with anchor #{anchor}", linked.display()));
                }
            }
        }
    }
    out
}

#[test]
fn every_relative_link_resolves() {
    let pages = pages();
    assert!(pages.len() > 5, "README.md and the docs/ pages: {pages:?}");
    let problems: Vec<String> = pages.iter().flat_map(|p| problems_of(p)).collect();
    assert!(problems.is_empty(), "{} broken link(s):\n{}", problems.len(), problems.join("\n"));
}

#[test]
fn every_docs_page_is_reachable_from_the_readme() {
    // Follow links from README.md; every docs/*.md page must be reached.
    let mut reached = BTreeSet::new();
    let mut todo = vec![PathBuf::from("README.md")];
    while let Some(rel) = todo.pop() {
        if !reached.insert(rel.clone()) {
            continue;
        }
        let text = std::fs::read_to_string(root().join(&rel)).unwrap();
        let dir = rel.parent().unwrap_or(Path::new("")).to_path_buf();
        for line in prose(&text) {
            for target in targets(&line) {
                let file = target.split('#').next().unwrap_or("");
                if file.ends_with(".md") && !file.contains("://") {
                    if let Some(p) = normalise(&dir.join(file)) {
                        if root().join(&p).exists() {
                            todo.push(p);
                        }
                    }
                }
            }
        }
    }
    let unreached: Vec<_> =
        pages().iter().map(|p| p.strip_prefix(root()).unwrap().to_path_buf()).filter(|p| !reached.contains(p)).collect();
    assert!(unreached.is_empty(), "pages no link from README.md leads to: {unreached:?}");
}

#[test]
fn the_checker_sees_what_it_should() {
    // The reading rules themselves, against hand-written cases.
    assert_eq!(
        slug("`bench loop`: closed-loop rate and paced release jitter"),
        "bench-loop-closed-loop-rate-and-paced-release-jitter"
    );
    assert_eq!(slug("clarabel's time limit: an upstream report"), "clarabels-time-limit-an-upstream-report");
    assert_eq!(slug("Measured (this machine, seed 1)"), "measured-this-machine-seed-1");
    assert_eq!(slug("Bring your own flight software (`--external`)"), "bring-your-own-flight-software---external");
    assert_eq!(slug("See [the keys](scenario-keys.md) — all"), "see-the-keys--all");
    let a = anchors("# A\n## Same\n```\n## Not a heading\n```\n## Same\n#not\n");
    assert_eq!(a, ["a", "same", "same-1"].iter().map(|s| s.to_string()).collect());
    assert_eq!(targets("see [x](a.md#b) and ![i](figures/f.svg \"t\")"), ["a.md#b", "figures/f.svg"]);
    assert_eq!(targets("[ref]: other.md#top"), ["other.md#top"]);
    assert!(!prose("a `[x](gone.md)` b\n```\n[y](gone.md)\n```").iter().any(|l| l.contains("gone")));
    assert_eq!(normalise(Path::new("docs/../README.md")), Some(PathBuf::from("README.md")));
    assert_eq!(normalise(Path::new("docs/../../shared/DESIGN.md")), None);
}
