//! MCAP export read back by an independent reader: a recorded paper-demo
//! (600 ticks, in-process) written as MCAP while it runs (`run --mcap`) and
//! exported afterwards from its log (`log --mcap`), each read by the
//! Python `mcap` package (tests/mcap/check_mcap.py), never by finepoint's
//! code. Checked: the seven channels and their schemas by name, one message
//! per tick on each, log times = the simulated time and in order, chunks
//! LZ4-compressed, scenario and seed in the metadata, and every field of
//! every wire message equal to `log --csv`, the truth equal to
//! trajectory.csv, the latency split equal to the CSV stamps.
//!
//! Needs a Python with `mcap` importable: `FINEPOINT_MCAP_PYTHON` (set by
//! `.ci/run`, which installs it into a venv), else `python3` if it has the
//! package. Without one the test prints SKIPPED and passes.

mod support;
use serde_json::Value;
use std::path::Path;
use std::process::Command;
use support::finepoint;

/// A Python interpreter that can `import mcap.reader`, or None (SKIPPED).
fn python() -> Option<String> {
    support::python_with("FINEPOINT_MCAP_PYTHON", "mcap.reader", "tests/mcap_round_trip.rs", "`pip install mcap`")
}

fn ok(args: &[&str]) -> String {
    let o = finepoint().args(args).output().expect("the binary starts");
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(0), "finepoint {args:?}: {err}");
    err
}

/// The Python reader's facts about `mcap`, compared with `csv` and `trajectory`.
fn read_back(py: &str, mcap: &Path, csv: &Path, trajectory: &Path) -> Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mcap/check_mcap.py");
    let o = Command::new(py).arg(script).args([mcap, csv, trajectory]).output().expect("python starts");
    assert!(o.status.success(), "check_mcap.py: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("check_mcap.py prints JSON")
}

const CHANNELS: [(&str, &str); 7] = [
    ("/sensors", "finepoint.SensorSample"),
    ("/estimate", "finepoint.Estimate"),
    ("/command", "finepoint.Command"),
    ("/applied", "finepoint.Applied"),
    ("/truth/attitude", "foxglove.PoseInFrame"),
    ("/truth/pointing", "finepoint.TruthPointing"),
    ("/latency", "finepoint.LatencySplit"),
];

fn check(facts: &Value, ticks: u64, source: &str) {
    let what = format!("{source}: {facts}");
    let channels = facts["channels"].as_object().unwrap();
    assert!(channels.len() >= 4, "at least 4 channels: {what}");
    let schemas = facts["schemas"].as_array().unwrap();
    assert!(schemas.len() >= 4, "at least 4 schemas: {what}");
    assert_eq!(facts["schema_encodings"], serde_json::json!(["jsonschema"]), "{what}");
    for (topic, schema) in CHANNELS {
        let c = &channels.get(topic).unwrap_or_else(|| panic!("channel {topic} missing: {what}"));
        assert_eq!(c["schema"], schema, "{topic}");
        assert_eq!(c["message_encoding"], "json", "{topic}");
        assert_eq!(c["count"].as_u64(), Some(ticks), "one message per tick on {topic}: {what}");
        assert_eq!(c["log_times_increasing"], true, "{topic}");
        assert_eq!(c["keys_in_schema"], true, "{topic}: a message key the schema does not declare");
        assert_eq!(c["required_present"], true, "{topic}: a required key missing");
        let compared = facts["compared"][topic].as_u64().unwrap_or(0);
        assert!(compared >= ticks, "{topic}: {compared} values compared, expected at least one per tick");
    }
    assert_eq!(facts["in_file_order"], true, "log times in order through the file");
    assert_eq!(facts["mismatches"], serde_json::json!([]), "MCAP values differ from the CSV export: {what}");
    assert!(facts["chunks"].as_u64().unwrap() >= 1, "{what}");
    assert_eq!(facts["chunk_compressions"], serde_json::json!(["lz4"]), "{what}");
    let run = &facts["metadata"]["finepoint.run"];
    assert_eq!(run["scenario_name"], "paper-demo", "{what}");
    assert_eq!(run["seed"], "1", "{what}");
    let toml = facts["metadata"]["finepoint.scenario"]["toml"].as_str().unwrap();
    assert!(toml.contains("name = \"paper-demo\"") && toml.contains("seed = 1"), "{toml}");
}

#[test]
fn a_recorded_paper_demo_reads_back_through_the_python_mcap_reader() {
    let Some(py) = python() else { return };
    let dir = tempfile::tempdir().unwrap();
    let d = |name: &str| dir.path().join(name);
    let (log, run_mcap, log_mcap, out, csv) = (d("run.fplog"), d("run.mcap"), d("log.mcap"), d("out"), d("csv"));
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let run = ["run", "configs/paper-demo.toml", "--transport", "inproc", "--record", &s(&log), "--mcap", &s(&run_mcap)];
    ok(&[&run[..], &["--out", &s(&out)]].concat());
    let err = ok(&["log", &s(&log), "--csv", &s(&csv), "--mcap", &s(&log_mcap)]);
    assert!(!err.contains("truth channels are left out"), "{err}");
    let trajectory = out.join("trajectory.csv");
    let from_run = read_back(&py, &run_mcap, &csv, &trajectory);
    check(&from_run, 600, "run --mcap");
    assert_eq!(from_run["end_to_end_known"].as_u64(), Some(600), "a run knows the scheduler's receipt of every command");
    let from_log = read_back(&py, &log_mcap, &csv, &trajectory);
    check(&from_log, 600, "log --mcap");
    assert_eq!(from_log["end_to_end_known"].as_u64(), Some(0), "a log does not keep the scheduler's receipt");
    assert_eq!(from_log["metadata"]["finepoint.run"]["source"], format!("log {}", s(&log)));
}
