//! A warmed-up tick of each flight node allocates nothing on the heap — the
//! estimator's MEKF step, the controller's LQR law and our side of the MPC
//! tick (none at all with the default active-set solver) — nor does a
//! warmed-up tick of the scheduler or a record written to
//! the log (with the ideal torquer and with reaction wheels), counted by a
//! global allocator over a thread-local window.
//!
//! The scheduler's tick over iceoryx2 makes exactly one allocation, and it
//! is iceoryx2 0.10.0's: every `Publisher::loan_uninit` creates the loaned
//! sample's shared state with `ArcSyncPolicy::new` (48 bytes,
//! src/port/details/chunk_mut_shared_state.rs:102), and the scheduler
//! publishes one sample per tick; the test pins it at exactly one per tick,
//! so anything we add shows. The one
//! allocation left per MPC tick is clarabel 0.11.1's: its `solve()` resets
//! its timers and `SubTimersMap::start_subtimer` (src/timers/timers.rs:82)
//! re-inserts into a fresh `HashMap` (404 bytes); the test pins it at
//! exactly one, so anything we add shows.

use finepoint_runtime::commands::run::{execute, Transport};
use finepoint_runtime::nodes::{ControllerNode, EstimatorNode};
use finepoint_runtime::process::{prefix_files, unique_prefix};
use finepoint_runtime::record::{read_log, LogHeader, LogWriter};
use finepoint_runtime::scenario::{load_scenario, Scenario};
use finepoint_runtime::scheduler::{run_inproc, run_ipc, IpcOptions, Mode, RunError, TickRecord};
use finepoint_runtime::transport::ipc::WaitStrategy;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::{Path, PathBuf};

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            COUNT.with(|n| n.set(n.get() + 1));
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            COUNT.with(|n| n.set(n.get() + 1));
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> u64 {
    COUNT.with(|n| n.set(0));
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    COUNT.with(|n| n.get())
}

#[test]
fn warmed_up_node_ticks_do_not_allocate() {
    for (name, clarabel, clarabel_allocs) in [("paper-demo", false, 0), ("paper-demo", true, 1), ("lqr-baseline", false, 0)] {
        let mut scn = load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs").join(format!("{name}.toml"))).unwrap();
        scn.clock.duration_s = 40.0;
        if clarabel {
            scn.controller.solver = finepoint_controller::SolverPreset::Fast;
        }
        let run = execute(&scn, &Transport::Inproc, Mode::Lockstep).unwrap();
        let mut est = EstimatorNode::from_scenario(&scn).unwrap();
        let mut ctl = ControllerNode::from_scenario(&scn).unwrap();
        for r in &run.records[..20] {
            let e = est.handle(&r.sample).unwrap();
            ctl.handle(&e);
        }
        for r in &run.records[20..] {
            let mut e = None;
            let n_est = allocations(|| e = Some(est.handle(&r.sample).unwrap()));
            let e = e.unwrap();
            let n_ctl = allocations(|| {
                ctl.handle(&e);
            });
            assert_eq!(n_est, 0, "{name}: estimator tick {} allocated {n_est} times", r.sample.tick);
            assert_eq!(n_ctl, clarabel_allocs, "{name}: controller tick {} allocated {n_ctl} times", r.sample.tick);
        }
    }
}

fn scenario(name: &str, duration_s: f64) -> Scenario {
    let mut scn = load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs").join(format!("{name}.toml"))).unwrap();
    scn.clock.duration_s = duration_s;
    scn
}

/// Ticks of a run left out of the scheduler's count (channels, buffers and
/// the pending queue reach their working size).
const SCHEDULER_WARMUP_TICKS: u64 = 20;

/// iceoryx2 0.10.0's allocations per `Publisher::loan_uninit` (see the top).
const ICEORYX2_ALLOCS_PER_LOAN: u64 = 1;

/// Start counting this thread's allocations afresh.
fn start_counting() {
    COUNT.with(|n| n.set(0));
    COUNTING.with(|c| c.set(true));
}

/// Stop counting; the allocations since [`start_counting`].
fn stop_counting() -> u64 {
    COUNTING.with(|c| c.set(false));
    COUNT.with(|n| n.get())
}

/// Drive a lockstep run with `run`, counting the scheduler thread's
/// allocations between one finished tick and the next (the whole tick:
/// plant, publish, receives, the pending queue); returns the ticks counted
/// and the fewest and the most allocations of one, each with its tick.
fn scheduler_allocations(
    run: impl FnOnce(&mut dyn FnMut(&TickRecord) -> Result<(), RunError>) -> u64,
) -> (u64, (u64, u64), (u64, u64)) {
    let (mut counted, mut fewest, mut most) = (0, (u64::MAX, 0), (0, 0));
    let ticks = run(&mut |r: &TickRecord| {
        let n = stop_counting();
        if r.sample.tick > SCHEDULER_WARMUP_TICKS {
            counted += 1;
            fewest = fewest.min((n, r.sample.tick));
            most = most.max((n, r.sample.tick));
        }
        start_counting();
        Ok(())
    });
    stop_counting();
    assert!(ticks > SCHEDULER_WARMUP_TICKS + 100, "the run finished {ticks} ticks");
    (counted, fewest, most)
}

#[test]
fn warmed_up_scheduler_ticks_do_not_allocate() {
    let mut scn = scenario("lqr-baseline", 0.0);
    scn.clock.duration_s = 400.0 * scn.clock.period_s;
    let (counted, _, (n, tick)) = scheduler_allocations(|on_tick| {
        let outcome = run_inproc(&scn, Mode::Lockstep, None, on_tick).unwrap();
        assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
        outcome.ticks
    });
    assert!(counted > 100);
    assert_eq!(n, 0, "inproc: scheduler tick {tick} allocated {n} times");
    let prefix = unique_prefix();
    let opts = IpcOptions {
        exe: PathBuf::from(env!("CARGO_BIN_EXE_finepoint")),
        wait: WaitStrategy::Block,
        stop: None,
        prefix: Some(prefix.clone()),
        pin: None,
        external: Default::default(),
    };
    let (counted, fewest, most) = scheduler_allocations(|on_tick| {
        let (outcome, _) = run_ipc(&scn, Mode::Lockstep, &opts, on_tick).unwrap();
        assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
        outcome.ticks
    });
    assert!(counted > 100);
    // iceoryx2's one allocation per loan (see the top), one sample published per tick.
    assert_eq!(most.0, ICEORYX2_ALLOCS_PER_LOAN, "ipc: scheduler tick {} allocated {} times", most.1, most.0);
    assert_eq!(fewest.0, ICEORYX2_ALLOCS_PER_LOAN, "ipc: scheduler tick {} allocated {} times", fewest.1, fewest.0);
    assert!(prefix_files(&prefix).is_empty(), "left behind: {:?}", prefix_files(&prefix));
}

#[test]
fn warmed_up_scheduler_ticks_with_reaction_wheels_do_not_allocate() {
    // The wheel plant (WheeledBody steps, magnetorquer field, magnetometer,
    // tachometers) adds nothing to the tick's heap use.
    let mut scn = scenario("reaction-wheels", 0.0);
    scn.clock.duration_s = 200.0 * scn.clock.period_s;
    let (counted, _, (n, tick)) = scheduler_allocations(|on_tick| {
        let outcome = run_inproc(&scn, Mode::Lockstep, None, on_tick).unwrap();
        assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
        outcome.ticks
    });
    assert!(counted > 100);
    assert_eq!(n, 0, "wheels, inproc: scheduler tick {tick} allocated {n} times");
}

#[test]
fn a_record_written_to_the_log_does_not_allocate() {
    let scn = scenario("paper-demo", 30.0);
    let run = execute(&scn, &Transport::Inproc, Mode::Lockstep).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.fplog");
    let header = LogHeader {
        finepoint_version: "test".into(),
        scenario_name: scn.name.clone(),
        scenario_toml: toml::to_string(&scn).unwrap(),
        seed: scn.seed,
        transport: "inproc".into(),
        mode: "lockstep".into(),
        contract_version: finepoint_msgs::CONTRACT_VERSION,
    };
    let mut log = LogWriter::create(&path, &header).unwrap();
    for r in &run.records[..20] {
        log.write_tick(r).unwrap();
    }
    for r in &run.records[20..] {
        let n = allocations(|| log.write_tick(r).unwrap());
        assert_eq!(n, 0, "writing tick {} allocated {n} times", r.sample.tick);
    }
    log.finish(finepoint_runtime::record::LogEnd::Completed).unwrap();
    // The frames are the log format's: they read back as the ticks written.
    let back = read_log(&path).unwrap();
    assert_eq!(back.ticks.len(), run.records.len());
    for (a, b) in back.ticks.iter().zip(&run.records) {
        assert_eq!((a.sample, a.estimate, a.command), (b.sample, b.estimate, b.command));
    }
}

/// A warmed-up controller tick with reaction wheels (allocation, null-space
/// law, desaturation) allocates nothing more than without them: 0 with the
/// LQR law and the active-set MPC, exactly clarabel's one per MPC tick.
#[test]
fn warmed_up_wheel_ticks_do_not_allocate() {
    for (name, solver, clarabel_allocs) in
        [("paper-demo", "active_set", 0), ("paper-demo", "fast", 1), ("lqr-baseline", "active_set", 0)]
    {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs").join(format!("{name}.toml"));
        let text = std::fs::read_to_string(path).unwrap().replace("plant_step_s = 0.01", "plant_step_s = 0.001")
            + "\n[actuator]\nkind = \"reaction_wheels\"\n[actuator.wheels]\nlayout = \"pyramid\"\n[actuator.magnetorquer]\n";
        let text = text.replace("[controller]\n", &format!("[controller]\nsolver = \"{solver}\"\n"));
        let scn = finepoint_runtime::scenario::parse_scenario(&text, Path::new("wheels.toml")).unwrap();
        let mut ctl = ControllerNode::from_scenario(&scn).unwrap();
        let mut cmd = finepoint_msgs::Command::default();
        let mut tick = |k: u64, cmd: &mut finepoint_msgs::Command| {
            let q = scn.target.attitude()
                * nalgebra::UnitQuaternion::from_scaled_axis(nalgebra::Vector3::new(2e-5, -1e-5, 3e-6) * (k as f64).sin());
            let e = finepoint_msgs::Estimate {
                tick: k,
                valid: 1,
                q_bn: [q.w, q.i, q.j, q.k],
                omega_b_rad_s: [1e-6, 0.0, -1e-6],
                wheel_speed_rad_s: [120.0 + k as f64, -90.0, 100.0, -110.0],
                magnetic_field_b_t: [2e-5, -1e-5, 3e-5],
                wheel_count: 4,
                magnetic_field_valid: 1,
                ..Default::default()
            };
            ctl.handle_into(&e, cmd);
        };
        for k in 0..20 {
            tick(k, &mut cmd);
        }
        for k in 20..40 {
            let n = allocations(|| tick(k, &mut cmd));
            assert_eq!(n, clarabel_allocs, "{name} tick {k}: {n} allocations");
            assert!(cmd.wheel_torque_nm.iter().all(|t| *t != 0.0) && cmd.dipole_b_am2 != [0.0; 3], "{name}: wheels commanded");
        }
    }
}
