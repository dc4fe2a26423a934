//! `finepoint scenario --defaults` prints every key with its default, unit
//! and doc, and parses back; `--resolve` fills a file's defaults in.

use std::process::{Command, Output};

fn finepoint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

#[test]
fn defaults_run_as_a_scenario_and_resolve_shows_every_key() {
    let dir = tempfile::tempdir().unwrap();
    let o = finepoint(&["scenario", "--defaults"]);
    assert!(o.status.success());
    let defaults = String::from_utf8(o.stdout).unwrap();
    assert!(defaults.contains("# control period (one tick)") && defaults.contains("[s]"), "{defaults}");
    // The printed defaults are a scenario that runs.
    let file = dir.path().join("defaults.toml");
    std::fs::write(&file, defaults.replace("duration_s = 600.0", "duration_s = 5.0")).unwrap();
    let o = finepoint(&["run", file.to_str().unwrap(), "--transport", "inproc", "--out", dir.path().join("o").to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // --resolve of paper-demo has the file's values and every default.
    let o = finepoint(&["scenario", "--resolve", "configs/paper-demo.toml"]);
    let resolved = String::from_utf8(o.stdout).unwrap();
    let t: toml::Table = toml::from_str(&resolved).unwrap();
    assert_eq!(t["target"]["ra_deg"].as_float(), Some(83.63));
    assert_eq!(t["estimator"]["propagation_substeps"].as_integer(), Some(10));
    let lines = |s: &str| s.lines().filter(|l| !l.starts_with('#') && l.contains(" = ")).count();
    assert_eq!(lines(&resolved), lines(&defaults), "the same keys, other values");
    let o = finepoint(&["scenario"]);
    assert_eq!(o.status.code(), Some(2));
}
