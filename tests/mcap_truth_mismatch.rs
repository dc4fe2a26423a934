//! A log whose plant this build does not reproduce (here: the header's
//! seed changed, so the re-run's sensor noise differs from tick 0) is
//! exported without the truth channels, naming the first differing tick
//! and channel; the wire channels and the latency split are all there. The
//! golden log, which this build reproduces, keeps all seven. Read back
//! with the mcap crate's own reader (the independent Python reader is
//! tests/mcap_round_trip.rs).

use finepoint_runtime::mcap_export::export_log;
use finepoint_runtime::record::read_log;
use std::collections::BTreeMap;
use std::path::Path;

/// Messages per topic and, per topic, whether the log times are 0, 1 s, 2 s, … in order.
fn read_back(path: &Path) -> BTreeMap<String, (u64, bool)> {
    let bytes = std::fs::read(path).unwrap();
    let mut out: BTreeMap<String, (u64, bool)> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let e = out.entry(m.channel.topic.clone()).or_insert((0, true));
        e.1 &= m.log_time == e.0 * 1_000_000_000;
        e.0 += 1;
    }
    out
}

#[test]
fn a_log_this_plant_does_not_reproduce_is_exported_without_truth() {
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/paper-demo-60.fplog");
    let dir = tempfile::tempdir().unwrap();
    let mut log = read_log(&golden).unwrap();
    let same = export_log(&log, &golden, &dir.path().join("same.mcap")).unwrap();
    assert!(same.truth_mismatch.is_none(), "{:?}", same.truth_mismatch);
    let topics = read_back(&same.path);
    assert_eq!(topics.len(), 7, "{topics:?}");
    assert!(topics.values().all(|&(n, timed)| n == 60 && timed), "{topics:?}");

    assert!(log.header.scenario_toml.contains("\nseed = 1\n"));
    log.header.scenario_toml = log.header.scenario_toml.replacen("\nseed = 1\n", "\nseed = 2\n", 1);
    let other = export_log(&log, &golden, &dir.path().join("other.mcap")).unwrap();
    let d = other.truth_mismatch.expect("a re-run with another seed differs");
    assert_eq!((d.tick, d.channel), (0, "sensors"), "{d:?}");
    let topics = read_back(&other.path);
    let names: Vec<&str> = topics.keys().map(String::as_str).collect();
    assert_eq!(names, ["/applied", "/command", "/estimate", "/latency", "/sensors"]);
    assert!(topics.values().all(|&(n, timed)| n == 60 && timed), "{topics:?}");
    assert_eq!(other.messages, 5 * 60);
}
