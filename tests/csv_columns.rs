//! Every CSV column `log --csv` and `disturbances` write is documented in
//! the README (unit and meaning), checked against the headers actually
//! written. The mechanism (tests/columns) takes any other CSV file too.

mod columns;

use std::process::{Command, Output};

fn finepoint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

#[test]
fn log_csv_and_disturbance_columns_are_documented() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("csv");
    let o = finepoint(&["log", "tests/golden/paper-demo-60.fplog", "--csv", csv.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let d = dir.path().join("dist");
    let o = finepoint(&["disturbances", "--trials", "2", "--periods", "1", "--out", d.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for (file, path) in [
        ("sensors.csv", csv.join("sensors.csv")),
        ("estimate.csv", csv.join("estimate.csv")),
        ("command.csv", csv.join("command.csv")),
        ("applied.csv", csv.join("applied.csv")),
        ("spectrum.csv", d.join("spectrum.csv")),
        ("trials.csv", d.join("trials.csv")),
    ] {
        let text = std::fs::read_to_string(&path).unwrap();
        columns::assert_documented(file, &columns::header(&text));
    }
}
