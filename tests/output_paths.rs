//! Issue 25, items 4, 6 and 7: an output that cannot be written is found
//! before the first tick — exit 2 naming the path and why (`--record` an
//! existing directory, `--out` / `log --csv` / a campaign's `--out` under a
//! regular file), and nothing is left behind (no `.partial`); an output
//! that fails while the run writes its files is exit 1 — and summary.json
//! is still written when a plot cannot be, with no hidden `.tmp` left.

mod support;
use std::path::Path;
use std::time::{Duration, Instant};
use support::*;

fn cmd(args: &[&str]) -> (Option<i32>, String) {
    let o = finepoint().args(args).output().unwrap();
    (o.status.code(), format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)))
}

fn hidden(dir: &Path) -> Vec<String> {
    let names = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned());
    names.filter(|n| n.starts_with('.')).collect()
}

#[test]
fn unwritable_outputs_are_refused_before_the_first_tick() {
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path(), 100.0, "");
    let (existing, file) = (dir.path().join("existing"), dir.path().join("file"));
    std::fs::create_dir(&existing).unwrap();
    std::fs::write(&file, "").unwrap();
    let under_file = file.join("sub");
    let out = dir.path().join("out");
    let (s, e, u, o) = (scn.to_str().unwrap(), existing.to_str().unwrap(), under_file.to_str().unwrap(), out.to_str().unwrap());
    let campaign = dir.path().join("c.toml");
    std::fs::write(&campaign, format!("name = \"c\"\nscenario = \"{s}\"\nseed = 1\ntrials_per_level = 1\n")).unwrap();
    let cases: [(&[&str], &str, &str); 4] = [
        (&["run", s, "--transport", "inproc", "--record", e, "--out", o], e, "is a directory"),
        (&["run", s, "--transport", "inproc", "--out", u], u, "Not a directory"),
        (&["log", "tests/golden/paper-demo-60.fplog", "--csv", u], u, "Not a directory"),
        (&["campaign", campaign.to_str().unwrap(), "--out", u], u, "Not a directory"),
    ];
    for (args, path, why) in cases {
        let started = Instant::now();
        let (code, t) = cmd(args);
        assert_eq!(code, Some(2), "{args:?}: {t}");
        assert!(t.contains(path) && t.contains(why), "{args:?}: expected {path} and {why:?} in {t}");
        assert!(started.elapsed() < Duration::from_secs(5), "{args:?} took {:?}", started.elapsed());
    }
    assert!(!Path::new(&format!("{e}.partial")).exists(), "a refused --record left its .partial");
    assert!(!out.join("trajectory.csv").exists(), "the refused run wrote outputs");
}

#[test]
fn a_plot_that_cannot_be_written_fails_the_run_but_keeps_summary_json() {
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path(), 10.0, "");
    let out = dir.path().join("out");
    // pointing.svg cannot replace a directory of that name: the write fails after the run.
    std::fs::create_dir_all(out.join("pointing.svg")).unwrap();
    let (code, t) = cmd(&["run", scn.to_str().unwrap(), "--transport", "inproc", "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(1), "an output failing while the run writes is exit 1: {t}");
    assert!(t.contains("pointing.svg"), "{t}");
    assert_eq!(summary(&out)["status"], "completed");
    assert!(out.join("trajectory.csv").exists());
    assert_eq!(hidden(&out), Vec::<String>::new(), "temporary files left behind");
}
