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

#[test]
fn the_guide_maps_every_section_to_its_type_and_help_names_every_status() {
    let page = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scenarios.md")).unwrap();
    let start = page.find("<!-- sections -->").expect("docs/scenarios.md has the section table");
    let rows: Vec<(String, String)> = page[start..]
        .lines()
        .skip(3)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(|c| c.trim().trim_matches('`')).collect();
            (cells[1].trim_matches(['[', ']']).to_string(), cells[2].to_string())
        })
        .collect();
    let expected: Vec<(String, String)> =
        finepoint_runtime::scenario::reference::SECTIONS.iter().map(|(s, t)| (s.to_string(), t.to_string())).collect();
    assert_eq!(rows, expected);
    // `run --help` names every status code by the name the messages use.
    let o = finepoint(&["run", "--help"]);
    let help = String::from_utf8_lossy(&o.stdout).into_owned();
    for code in 0..=5 {
        let name = finepoint_msgs::status::name(code);
        assert!(
            help.lines().any(|l| l.trim_start().starts_with(&format!("{code} {name} "))),
            "no status {code} {name} in:\n{help}"
        );
    }
    assert!(help.contains("15 for the full 15-state MEKF, 3 for attitude"), "{help}");
}
