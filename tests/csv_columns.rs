//! Every CSV column finepoint writes (run's trajectory.csv, `log --csv`,
//! `disturbances`, campaign summary.csv, `bench mpc`, the `sensing` sweeps,
//! a paced run's misses.csv)
//! is documented in docs/csv-columns.md (unit and meaning), checked against the
//! headers actually written.

mod columns;

use std::process::{Command, Output};

fn finepoint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

#[test]
fn every_csv_column_written_is_documented() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("csv");
    let o = finepoint(&["log", "tests/golden/paper-demo-60.fplog", "--csv", csv.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let d = dir.path().join("dist");
    let o = finepoint(&["disturbances", "--trials", "2", "--periods", "1", "--out", d.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let run = dir.path().join("run");
    let o = finepoint(&["run", "tests/golden/paper-demo-60.toml", "--transport", "inproc", "--out", run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let paced = dir.path().join("paced");
    let args =
        ["run", "tests/golden/paper-demo-60.toml", "--mode", "paced", "--speedup", "100", "--out", paced.to_str().unwrap()];
    let o = finepoint(
        &[&args[..], &["--set", "timing.controller_delay_s=0.02", "--set", "timing.controller_delay_every=20"]].concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let sens = dir.path().join("sensing");
    let o = finepoint(&["sensing", "--rate-sweep", "--grasp-sweep", "--out", sens.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bench = dir.path().join("bench");
    let o = finepoint(&["bench", "mpc", "--horizons", "10", "--ticks", "20", "--out", bench.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let camp = dir.path().join("campaign");
    let file = dir.path().join("c.toml");
    let base = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/lqr-baseline.toml");
    std::fs::write(
        &file,
        format!(
            "name = \"c\"\nseed = 1\nscenario = \"{}\"\ntrials_per_level = 1\nwarmup_s = 0.0\nmeasure_s = 5.0\n",
            base.display()
        ),
    )
    .unwrap();
    let o = finepoint(&["campaign", file.to_str().unwrap(), "--out", camp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for (file, path) in [
        ("trajectory.csv", run.join("trajectory.csv")),
        ("misses.csv", paced.join("misses.csv")),
        ("summary.csv", camp.join("summary.csv")),
        ("bench_mpc.csv", bench.join("bench_mpc.csv")),
        ("rate_sweep.csv", sens.join("rate_sweep.csv")),
        ("grasp_sweep.csv", sens.join("grasp_sweep.csv")),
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
