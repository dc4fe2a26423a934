//! Paced mode: ticks released at absolute wall-clock instants with a
//! deadline of `deadline_fraction` of the period. A controller made slow on
//! every 10th tick (the [timing] knob) misses exactly those deadlines; the
//! plant holds the last command, and the trajectory records what was applied.

use finepoint_msgs::status;
use finepoint_runtime::commands::run::{execute, Transport};
use finepoint_runtime::scenario::load_scenario;
use finepoint_runtime::scheduler::{IpcOptions, Mode};
use finepoint_runtime::transport::ipc::WaitStrategy;
use std::path::{Path, PathBuf};

#[test]
fn slow_controller_misses_the_expected_deadlines() {
    let mut scn = load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml")).unwrap();
    scn.clock.duration_s = 40.0;
    // Speedup 10: 100 ms wall-clock ticks, a 50 ms deadline; the controller
    // sleeps 80 ms on ticks 0, 10, 20, 30 and answers in ~1 ms otherwise.
    scn.timing.controller_delay_s = 0.08;
    scn.timing.controller_delay_every = 10;
    let t = Transport::Ipc(IpcOptions {
        exe: PathBuf::from(env!("CARGO_BIN_EXE_finepoint")),
        wait: WaitStrategy::Block,
        stop: None,
        prefix: None,
        pin: None,
    });
    let o = execute(&scn, &t, Mode::Paced { speedup: 10.0 }).unwrap();
    let d = &o.summary.deadline;
    assert_eq!(d.budget_ns, 50_000_000);
    let missed: Vec<u64> = o.records.iter().filter(|r| r.timing.missed).map(|r| r.sample.tick).collect();
    assert_eq!(missed, vec![0, 10, 20, 30]);
    assert_eq!(d.misses, 4);
    for r in o.records.iter().filter(|r| r.timing.missed) {
        assert_eq!(r.command.status, status::HELD);
        // Held: the applied torque is the previous tick's command.
        let prev = r.sample.tick.checked_sub(1).map(|k| o.records[k as usize].applied_b_nm).unwrap_or_default();
        assert_eq!(r.applied_b_nm, prev);
    }
    assert_eq!(o.summary.mode, "paced");
    assert_eq!(o.summary.latency["release_jitter"].count, 40);
}
