//! The applied instant is part of the record: a run with a computational
//! delay, and a paced run whose commands take effect at their measured
//! arrival (`timing.apply_command = "at_arrival"`), both replay bit for bit
//! with `--full` (the plant re-driven with the recorded switch steps). In
//! the arrival run each command's switch step is its measured lateness
//! (scheduler receive − tick release, × speedup, in plant steps); a command
//! never takes effect before its controller published it. Lockstep refuses
//! "at_arrival", naming the key and the fix.

use finepoint_runtime::commands::run::{create_log, execute, execute_with, Transport};
use finepoint_runtime::record::{read_log, replay, LogEnd};
use finepoint_runtime::scenario::{load_scenario, ApplyCommand, Scenario};
use finepoint_runtime::scheduler::{Mode, TickRecord};
use std::path::Path;

fn scenario(name: &str) -> Scenario {
    load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs").join(format!("{name}.toml"))).unwrap()
}

/// Run `scn` in `mode` recording into a temporary log, then replay it with `--full`.
fn record_and_replay(scn: &Scenario, mode: Mode) -> Vec<TickRecord> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.fplog");
    // The header a `run --record` writes (its mode spelled as the CLI's).
    let mut w = create_log(&path, scn, "inproc", mode).unwrap();
    let mut records = Vec::new();
    execute_with(scn, &Transport::Inproc, mode, &mut |t, _| {
        records.push(*t);
        w.write_tick(t).map_err(|e| finepoint_runtime::scheduler::RunError::Record(e.to_string()))
    })
    .unwrap();
    w.finish(LogEnd::Completed).unwrap();
    let log = read_log(&path).unwrap();
    let report = replay(&log, &Transport::Inproc, true).unwrap();
    assert_eq!(report.difference, None, "{}: replay differs", scn.name);
    assert_eq!(report.ticks, records.len() as u64);
    records
}

#[test]
fn a_delayed_run_replays_bit_for_bit() {
    let mut scn = scenario("delay-10hz");
    scn.clock.duration_s = 20.0;
    let o = record_and_replay(&scn, Mode::Lockstep);
    assert!(o.iter().all(|r| r.interval.switch_steps == 10), "50 ms at a 5 ms plant step");
}

#[test]
fn commands_take_effect_at_their_measured_arrival_and_replay() {
    let mut scn = scenario("paper-demo");
    scn.clock.duration_s = 30.0;
    scn.clock.plant_step_s = 0.001;
    scn.timing.apply_command = ApplyCommand::AtArrival;
    let speedup = 20.0;
    let o = record_and_replay(&scn, Mode::Paced { speedup });
    let steps = scn.clock.steps_per_tick() as u32;
    let mut arrived = 0;
    for r in &o {
        if r.timing.missed {
            assert_eq!(r.interval.switch_steps, 0, "a missed command holds the last one from t_k");
            continue;
        }
        arrived += 1;
        let late_sim_s = (r.timing.command_received_mono_ns - r.timing.release_mono_ns) as f64 * 1e-9 * speedup;
        let expected = ((late_sim_s / scn.clock.plant_step_s).round() as u32).min(steps);
        assert_eq!(r.interval.switch_steps, expected, "tick {}", r.sample.tick);
        // Received after the controller published it, so not before that.
        let published_sim_s = (r.command.publish_mono_ns.saturating_sub(r.timing.release_mono_ns)) as f64 * 1e-9 * speedup;
        assert!(f64::from(r.interval.switch_steps) + 0.5 >= published_sim_s / scn.clock.plant_step_s, "tick {}", r.sample.tick);
    }
    assert!(arrived > 0, "no command arrived in time at speedup {speedup}");
}

#[test]
fn lockstep_refuses_at_arrival_by_name() {
    let mut scn = scenario("paper-demo");
    scn.timing.apply_command = ApplyCommand::AtArrival;
    let e = execute(&scn, &Transport::Inproc, Mode::Lockstep).err().expect("refused").to_string();
    assert!(e.contains("timing.apply_command") && e.contains("--mode paced"), "{e}");
}
