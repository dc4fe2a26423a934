//! `finepoint run`'s progress line (issue 26): drawn on stderr only when
//! stderr is a terminal — a paced run under a pseudo-terminal (`script`)
//! shows "run paper-demo [===…] k/n" — and never otherwise: with stderr a
//! pipe (tests, CI) stderr carries no bar and `--json` stdout is exactly the
//! summary.
//!
//! Seen failing: with `shows_progress` returning false the pseudo-terminal
//! test went red (no "run paper-demo [" in its output).

use std::path::Path;
use std::process::Command;

fn scenario() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml").to_str().unwrap().to_string()
}

/// A paced 20 s run at 20× real time (about a second of wall time).
const ARGS: [&str; 9] = ["--mode", "paced", "--speedup", "20", "--transport", "inproc", "--set", "clock.duration_s=20", "--json"];

#[test]
fn no_progress_line_without_a_terminal_and_json_stdout_stays_clean() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let o = Command::new(env!("CARGO_BIN_EXE_finepoint"))
        .args(["run", &scenario(), "--out", out.to_str().unwrap()])
        .args(ARGS)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).expect("--json stdout is one JSON document");
    assert_eq!(summary["ticks"], 20);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("run paper-demo [") && !err.contains('\r'), "a progress line on a pipe: {err}");
}

#[test]
fn a_paced_run_on_a_terminal_shows_its_progress() {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let Some(script) = std::env::split_paths(&path).map(|d| d.join("script")).find(|p| p.is_file()) else {
        eprintln!("*** SKIPPED: no `script` (util-linux) for a pseudo-terminal ***");
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    // stdout to a file, stderr to the pseudo-terminal `script` records.
    let json = tmp.path().join("summary.json");
    let inner = format!(
        "{} run {} --out {} {} > {}",
        env!("CARGO_BIN_EXE_finepoint"),
        scenario(),
        out.display(),
        ARGS.join(" "),
        json.display()
    );
    let o = Command::new(script).args(["-q", "-e", "-c", &inner, "/dev/null"]).output().unwrap();
    assert!(o.status.success(), "{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    let terminal = String::from_utf8_lossy(&o.stdout);
    assert!(terminal.contains("run paper-demo ["), "no progress line on the terminal: {terminal:?}");
    let summary: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).expect("stdout stays the summary");
    assert_eq!(summary["ticks"], 20);
}
