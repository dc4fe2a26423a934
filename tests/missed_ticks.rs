//! A missed or late tick never pollutes, and its time is blamed by measure.
//!
//! * In process, on the ticks of a real run: a tick whose estimate never
//!   arrived (the scheduler's stand-in) has zero knowledge columns, is
//!   marked `never_arrived`, and leaves NEES and LOS knowledge exactly the
//!   means over the other ticks (the reference: the untouched run's own
//!   per-tick metrics); a tick whose estimate came late keeps its values
//!   and counts.
//! * The blame split of a missed tick with known stamps is the spans
//!   between them, exactly, and sums to its arrival − scheduled release.
//! * Over iceoryx2, paced: the [timing] knob makes the controller sleep
//!   80 ms on every 10th tick against a 50 ms deadline, so those ticks miss
//!   whatever the machine's speed; every trajectory.csv value is finite,
//!   each slow tick is marked held and is in misses.csv blamed on the
//!   controller, the worst overrun is past 30 ms, and every statistic of
//!   the summary is a number. Other ticks may miss too on a loaded machine;
//!   nothing here counts on how many.

mod support;
use finepoint_msgs::status;
use finepoint_runtime::commands::run::{execute, Transport};
use finepoint_runtime::run_report::{estimate_status, Blamer, Latency, MissClass, RunStats, TrajectoryRow};
use finepoint_runtime::scenario::load_scenario;
use finepoint_runtime::scheduler::Mode;
use std::path::Path;

#[test]
fn a_stand_in_estimate_counts_nowhere_and_a_late_one_counts() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scn = load_scenario(&root.join("tests/golden/paper-demo-60.toml")).unwrap();
    let run = execute(&scn, &Transport::Inproc, Mode::Lockstep).unwrap();
    let (lost, late) = (30usize, 31usize);
    let mut records = run.records.clone();
    let r = &mut records[lost];
    r.estimate = finepoint_msgs::Estimate { tick: r.sample.tick, t_ns: r.sample.t_ns, ..Default::default() };
    r.timing.estimate_missing = true;
    r.timing.missed = true;
    records[late].timing.estimate_missing = true;
    records[late].timing.estimate_late = true;
    let mut stats = RunStats::new(&run.scenario, 0.0, Latency::new(0, false));
    let metrics: Vec<_> = records.iter().map(|r| stats.push(r)).collect();

    assert_eq!(metrics[lost].estimate_status, estimate_status::NEVER_ARRIVED);
    assert_eq!(metrics[late].estimate_status, estimate_status::LATE);
    let row = TrajectoryRow::new(&records[lost], &metrics[lost]);
    let knowledge = [row.att_err_est_x_arcsec, row.att_err_est_y_arcsec, row.att_err_est_z_arcsec, row.nees];
    assert_eq!(knowledge, [0.0; 4], "a stand-in's estimate columns are 0, not junk");
    assert_eq!(row.estimate_status, estimate_status::NEVER_ARRIVED);
    let on_time = finepoint_runtime::run_report::TickMetrics { estimate_status: estimate_status::ON_TIME, ..metrics[late] };
    assert_eq!(on_time, run.metrics[late], "a late estimate is the estimator's own: same metrics");
    // The reference: the untouched run's per-tick metrics, the lost tick left out.
    let others: Vec<_> = run.metrics.iter().enumerate().filter(|(k, _)| *k != lost).map(|(_, m)| m).collect();
    let mean = |f: &dyn Fn(&finepoint_runtime::run_report::TickMetrics) -> f64| {
        others.iter().map(|m| f(m)).sum::<f64>() / others.len() as f64
    };
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(stats.nees.value(), mean(&|m| m.nees)) < 1e-12, "{} vs {}", stats.nees.value(), mean(&|m| m.nees));
    assert!(rel(stats.nees_attitude.value(), mean(&|m| m.nees_attitude)) < 1e-12);
    let knowledge_rms = mean(&|m| m.knowledge_err_rad.y.hypot(m.knowledge_err_rad.z).powi(2)).sqrt();
    assert!(rel(stats.whole.los_knowledge_rad.value_or(f64::NAN), knowledge_rms) < 1e-12);
    // Pointing is truth: every tick counts, the lost one too.
    assert_eq!(stats.whole.ticks, records.len() as u64);
    assert_eq!((stats.counts.estimate_never_arrived, stats.counts.estimate_late), (1, 1));
}

#[test]
fn the_blame_of_a_missed_tick_is_the_spans_between_its_stamps() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scn = load_scenario(&root.join("tests/golden/paper-demo-60.toml")).unwrap();
    let run = execute(&scn, &Transport::Inproc, Mode::Lockstep).unwrap();
    let (mut prev, mut r) = (run.records[4], run.records[5]);
    let t0 = 1_000_000_000;
    // The previous tick: the estimator published at +150 µs, the controller at +9 ms (slow).
    prev.timing.deadline_mono_ns = t0 - 5_000_000;
    prev.estimate.publish_mono_ns = t0 + 150_000;
    prev.command.publish_mono_ns = t0 + 9_000_000;
    // This tick, scheduled at t0, released 40 µs late; deadline t0 + 5 ms.
    r.timing.release_jitter_ns = 40_000;
    r.timing.deadline_mono_ns = t0 + 5_000_000;
    r.sample.publish_mono_ns = t0 + 40_000;
    r.estimate.received_mono_ns = t0 + 160_000; // 110 µs of its hop behind the previous estimate
    r.estimate.publish_mono_ns = t0 + 200_000;
    r.timing.missed = true;
    r.timing.late_command_input_mono_ns = t0 + 9_100_000; // 8.8 ms behind the previous command
    r.timing.late_command_received_mono_ns = t0 + 9_400_000;
    let mut b = Blamer::default();
    b.split(&prev);
    let got = b.split(&r).expect("a missed tick is blamed");
    let s = got.spans;
    assert_eq!(got.class, MissClass::MissedLate);
    assert_eq!(
        [
            s.release,
            s.sample_hop,
            s.estimator_queue,
            s.estimator_compute,
            s.estimate_hop,
            s.controller_queue,
            s.controller_compute,
            s.command_hop
        ],
        [40_000, 10_000, 110_000, 40_000, 100_000, 8_800_000, 300_000, 0]
    );
    assert_eq!(got.ns, [40_000, 110_000, 150_000, 9_100_000]);
    assert_eq!(got.ns.iter().sum::<u64>(), 9_400_000, "the split covers scheduled release → arrival");
    assert_eq!(got.past_deadline_ns, 4_400_000);
    assert_eq!(format!("{:?}", got.dominant()), "Controller");
    // Released 100 ms late, after its own deadline: the command, 1 ms after
    // that release, is 96 ms past the deadline, and the blame says whose.
    r.timing.release_jitter_ns = 100_000_000;
    r.sample.publish_mono_ns = t0 + 100_000_000;
    r.estimate.received_mono_ns = t0 + 100_100_000;
    r.estimate.publish_mono_ns = t0 + 100_150_000;
    r.timing.late_command_input_mono_ns = t0 + 100_200_000;
    r.timing.late_command_received_mono_ns = t0 + 101_000_000;
    let mut latency = Latency::new(5_000_000, true);
    latency.record(&r);
    assert_eq!(latency.deadline.worst_overrun_ns, 96_000_000, "past the tick's own deadline, not release + budget");
    let got = Blamer::default().split(&r).unwrap();
    assert_eq!((got.past_deadline_ns, format!("{:?}", got.dominant())), (96_000_000, "Release".to_string()));
}

/// trajectory.csv's header and rows, every cell checked to be a finite number.
fn finite_rows(path: &Path) -> (csv::StringRecord, Vec<csv::StringRecord>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().clone();
    let rows: Vec<_> = r.records().map(|x| x.unwrap()).collect();
    for (k, row) in rows.iter().enumerate() {
        for (name, cell) in header.iter().zip(row.iter()) {
            let v: f64 = cell.parse().unwrap_or_else(|_| panic!("row {k}: {name} = {cell:?} is not a number"));
            assert!(v.is_finite(), "row {k}: {name} = {v}");
        }
    }
    (header, rows)
}

#[test]
fn a_tick_missed_on_purpose_is_marked_blamed_and_pollutes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let extra = "\n[timing]\ncontroller_delay_s = 0.08\ncontroller_delay_every = 10\n[report]\nsettled_after_s = 5.0\n";
    let scn = support::scenario(dir.path(), 40.0, extra);
    let out = dir.path().join("out");
    let args = ["run", scn.to_str().unwrap(), "--mode", "paced", "--speedup", "10", "--out", out.to_str().unwrap()];
    let child = support::spawn(&args);
    let pid = child.id();
    let (code, _, _, err) = support::wait_exit(child, std::time::Duration::from_secs(60));
    assert!(code.success(), "{err}");
    support::assert_no_shm(pid);
    let (header, rows) = finite_rows(&out.join("trajectory.csv"));
    assert_eq!(rows.len(), 40);
    let status_col = header.iter().position(|c| c == "status").unwrap();
    let s = support::summary(&out);
    let misses = csv::Reader::from_path(out.join("misses.csv")).unwrap().deserialize::<serde_json::Value>().count();
    assert_eq!(misses as u64, s["deadline"]["misses"].as_u64().unwrap() + s["mpc"]["late_solve_fallbacks"].as_u64().unwrap());
    let mut r = csv::Reader::from_path(out.join("misses.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let missed: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    for k in (0..40).step_by(10) {
        assert_eq!(rows[k][status_col].parse::<u32>().unwrap(), status::HELD, "slow tick {k} is marked held");
        let m = missed.iter().find(|m| m[col("tick")] == *k.to_string()).unwrap_or_else(|| panic!("tick {k} not in misses.csv"));
        assert_eq!(&m[col("class")], "missed_late");
        assert_eq!(&m[col("dominant")], "controller", "tick {k}: {m:?}");
        assert!(m[col("past_deadline_us")].parse::<f64>().unwrap() >= 30_000.0, "{m:?}");
    }
    let d = &s["deadline"];
    assert!(d["worst_overrun_ns"].as_u64().unwrap() >= 30_000_000, "{d}");
    assert!(d["blame"]["missed_late"]["dominant_ticks"]["controller"].as_u64().unwrap() >= 4, "{d}");
    for key in ["nees_mean", "nees_attitude_mean", "rms_los_knowledge_settled_arcsec"] {
        assert!(s["estimator"][key].as_f64().is_some_and(f64::is_finite), "estimator.{key}: {}", s["estimator"]);
    }
    for key in ["rms_los_arcsec", "p95_los_arcsec", "p99_los_arcsec", "max_los_arcsec"] {
        assert!(s["pointing"][key].as_f64().is_some_and(f64::is_finite), "pointing.{key}: {}", s["pointing"]);
    }
}
