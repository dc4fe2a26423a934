//! A late solve falls back to LQR instead of missing the deadline: in paced
//! mode each solve's budget is the time from its start to its command's
//! deadline less `timing.publish_margin_s`, capped by
//! `controller.solve_time_limit_s`; with a 10 ns cap every solve reaches
//! it, the LQR law's command is sent in time, and summary.json counts each
//! such tick in `mpc.late_solve_fallbacks` (not in `fallbacks`), with no
//! deadline miss — over the in-process and the iceoryx2 transports (the
//! controller process is told the pace). Lockstep runs have no budget.

use std::process::Command;

fn run(args: &[&str]) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_finepoint"))
        .args(["run", "configs/paper-demo.toml", "--set", "clock.duration_s=20", "--out", dir.path().to_str().unwrap()])
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_solve_past_its_time_limit_falls_back_to_lqr_and_is_counted() {
    for transport in ["inproc", "ipc"] {
        // 1 s ticks at 50× → a 20 ms wall period, a 10 ms deadline, a 10 ns cap.
        let s =
            run(&["--transport", transport, "--mode", "paced", "--speedup", "50", "--set", "controller.solve_time_limit_s=1e-8"]);
        let (mpc, deadline) = (&s["mpc"], &s["deadline"]);
        let budget_s = deadline["budget_ns"].as_f64().unwrap() * 1e-9;
        assert!((budget_s - 0.01).abs() < 1e-9, "{transport}: budget {budget_s}");
        assert_eq!(mpc["solve_time_limit_s"], 1e-8, "{transport}");
        // The scheduler's reckoning of each budget is capped the same way.
        assert!(mpc["solve_budget_us"]["p50"].as_f64().unwrap() <= 0.01, "{transport}: {mpc}");
        let valid = 20 - mpc["no_estimate"].as_u64().unwrap();
        assert_eq!(mpc["late_solve_fallbacks"], valid, "{transport}: {mpc}");
        assert_eq!(mpc["fallbacks"], 0, "{transport}: a late solve is not a failed one");
        assert_eq!(mpc["solved"], 0, "{transport}: {mpc}");
        assert_eq!(deadline["misses"], 0, "{transport}: the fallback must beat the deadline: {deadline}");
    }
    // No cap by default: the budget is the time to the deadline less the
    // margin (10 ms − 0.2 ms less the estimate's arrival); lockstep: none.
    let paced = run(&["--transport", "inproc", "--mode", "paced", "--speedup", "50"]);
    assert!(paced["mpc"]["solve_time_limit_s"].is_null());
    let p50 = paced["mpc"]["solve_budget_us"]["p50"].as_f64().unwrap();
    assert!(p50 > 0.0 && p50 <= 9800.0, "{}", paced["mpc"]);
    let lockstep = run(&["--transport", "inproc"]);
    assert!(lockstep["mpc"]["solve_time_limit_s"].is_null() && lockstep["mpc"]["solve_budget_us"].is_null());
    assert_eq!(lockstep["mpc"]["late_solve_fallbacks"], 0);
}

#[test]
fn lockstep_refuses_a_time_limit_and_replay_of_late_fallbacks_compares_the_ticks_before() {
    let finepoint = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    // A wall-clock limit in lockstep would make the digest machine-dependent.
    let o = finepoint(&["run", "configs/paper-demo.toml", "--set", "controller.solve_time_limit_s=0.01", "--out", out]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("solve_time_limit_s"));
    // A margin that leaves no time before the deadline (1 ms ticks, a 0.5 ms
    // deadline) is refused before anything runs, naming the key.
    let margin = ["--mode", "paced", "--speedup", "1000", "--set", "timing.publish_margin_s=0.0005", "--out", out];
    let o = finepoint(&[&["run", "configs/paper-demo.toml"], &margin[..]].concat());
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("timing.publish_margin_s"), "{}", String::from_utf8_lossy(&o.stderr));
    // The removed share of the budget is refused by name, not ignored.
    let o = finepoint(&["run", "configs/paper-demo.toml", "--set", "controller.solve_time_fraction=0.5", "--out", out]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("controller.solve_time_fraction"));
    // A paced recording whose solves all reach their budget: the header
    // carries the cap, and replay (no budget) compares the ticks before the
    // first late fallback instead of calling the QP's command a change of behaviour.
    let log = dir.path().join("late.fplog");
    let log_s = log.to_str().unwrap();
    let args = ["--mode", "paced", "--speedup", "50", "--set", "controller.solve_time_limit_s=1e-8"];
    let o = finepoint(
        &[&["run", "configs/paper-demo.toml", "--set", "clock.duration_s=20", "--out", out, "--record", log_s], &args[..]]
            .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let header = finepoint(&["log", log_s, "--scenario"]);
    assert!(String::from_utf8_lossy(&header.stdout).contains("solve_time_limit_s"), "the header must state the cap");
    let r = finepoint(&["replay", log_s]);
    let text = format!("{}{}", String::from_utf8_lossy(&r.stdout), String::from_utf8_lossy(&r.stderr));
    assert!(r.status.success(), "{text}");
    assert!(text.contains("late-solve fallback"), "{text}");
}
