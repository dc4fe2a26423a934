//! `--mcap` on bad input: a log that is not there, a folder that does not
//! exist, a directory as the file. Each exits 2 with a message naming the
//! path, before anything runs (no run's files, no MCAP left behind), and
//! never panics.

mod support;
use std::path::Path;
use support::finepoint;

/// Exit code and stderr of `finepoint args…`.
fn refused(args: &[&str]) -> String {
    let o = finepoint().args(args).output().expect("the binary starts");
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "finepoint {args:?} should exit 2: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn log_mcap_of_a_missing_log_names_the_log() {
    let dir = tempfile::tempdir().unwrap();
    let (log, out) = (dir.path().join("nothing.fplog"), dir.path().join("out.mcap"));
    let err = refused(&["log", log.to_str().unwrap(), "--mcap", out.to_str().unwrap()]);
    assert!(err.contains(log.to_str().unwrap()), "{err}");
    assert!(!out.exists() && !Path::new(&format!("{}.partial", out.display())).exists());
}

#[test]
fn log_mcap_into_a_missing_folder_or_a_directory_names_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such-folder/out.mcap");
    let err = refused(&["log", "tests/golden/paper-demo-60.fplog", "--mcap", missing.to_str().unwrap()]);
    assert!(err.contains(missing.to_str().unwrap()) && err.contains("does not exist"), "{err}");
    let err = refused(&["log", "tests/golden/paper-demo-60.fplog", "--mcap", dir.path().to_str().unwrap()]);
    assert!(err.contains(dir.path().to_str().unwrap()) && err.contains("directory"), "{err}");
}

#[test]
fn run_mcap_to_an_unwritable_path_fails_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mcap = dir.path().join("no-such-folder/run.mcap");
    let base = ["run", "tests/golden/paper-demo-60.toml", "--transport", "inproc", "--out", out.to_str().unwrap(), "--mcap"];
    let err = refused(&[&base[..], &[mcap.to_str().unwrap()]].concat());
    assert!(err.contains(mcap.to_str().unwrap()), "{err}");
    assert!(!out.exists(), "the run must not start: {} exists", out.display());
}
