//! `finepoint bench loop` and `--realtime`: the report has its documented
//! keys, every run produced the ticks asked for, one paced entry per period
//! asked for, the bare loop and the paced scheduler were both measured with
//! the same sample count, the ratios, fractions and verdicts follow from the
//! measured figures, and what `--realtime` reports is true —
//! checked against an independent probe in this test process (can a thread
//! here get SCHED_FIFO? can it mlockall?), against /proc/<pid>/stat of the
//! live node processes, and under `setpriv` with the capabilities dropped,
//! where everything must say "refused" and the run still succeed.
//! Timing values themselves are never asserted.
//!
//! (Slightly above 300 lines on purpose: the independent probes of what a
//! process here may get — SCHED_FIFO, mlockall, timer slack — serve all
//! four tests; split, each file would carry a copy.)

use serde_json::Value;
use std::process::{Command, Output, Stdio};

fn finepoint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_finepoint")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

fn json(o: &Output) -> Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Can a thread of this process get SCHED_FIFO? (Tried on a throw-away thread.)
fn fifo_permitted() -> bool {
    std::thread::spawn(|| {
        let p = libc::sched_param { sched_priority: 10 };
        // SAFETY: changes only this short-lived thread's policy.
        unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &p) == 0 }
    })
    .join()
    .unwrap()
}

/// Can this process lock its memory? (Locked and unlocked at once.)
fn mlockall_permitted() -> bool {
    // SAFETY: mlockall/munlockall take flags only.
    unsafe {
        let ok = libc::mlockall(libc::MCL_CURRENT) == 0;
        libc::munlockall();
        ok
    }
}

/// This thread's timer slack (a child process inherits it).
fn own_timer_slack_ns() -> u64 {
    // SAFETY: PR_GET_TIMERSLACK takes no pointer.
    unsafe { libc::prctl(libc::PR_GET_TIMERSLACK, 0, 0, 0, 0) as u64 }
}

const BENCH: &[&str] = &["bench", "loop", "--ticks", "20", "--periods-ms", "3", "--json"];

#[test]
fn bench_loop_reports_every_transport_and_both_jitters_with_equal_counts() {
    let r = json(&finepoint(BENCH));
    for k in ["scenario", "period_s", "ticks", "lockstep", "paced_transport", "paced", "placement", "realtime"] {
        assert!(!r[k].is_null(), "key {k} missing: {r}");
    }
    assert_eq!(r["ticks"], 20);
    assert_eq!(r["paced_transport"], "ipc");
    let lockstep = r["lockstep"].as_array().unwrap();
    let names: Vec<&str> = lockstep.iter().map(|t| t["transport"].as_str().unwrap()).collect();
    assert_eq!(names, ["direct", "inproc", "ipc"]);
    for t in lockstep {
        assert_eq!(t["ticks"], 20, "{t}");
        let tps = t["ticks_per_s"].as_f64().unwrap();
        assert!(tps > 0.0 && t["wall_s"].as_f64().unwrap() > 0.0, "{t}");
        // 1 s control period: the real-time factor is the tick rate in ticks/s.
        assert!((t["realtime_factor"].as_f64().unwrap() / (tps * r["period_s"].as_f64().unwrap()) - 1.0).abs() < 1e-12);
    }
    let paced = r["paced"].as_array().unwrap();
    assert_eq!(paced.iter().map(|p| p["transport"].as_str().unwrap()).collect::<Vec<_>>(), ["ipc"]);
    assert_eq!(paced[0]["period_ms"], 3.0);
    check_paced(paced, 20);
    let rt = &r["realtime"];
    assert_eq!(rt["requested"], false);
    assert_eq!(rt["sched_fifo"]["status"], "not_requested");
    assert_eq!(rt["mlockall"]["status"], "not_requested");
    assert_eq!(rt["timer_slack_ns"].as_u64().unwrap(), own_timer_slack_ns());
    assert!(rt["nodes"].as_object().unwrap().is_empty(), "{rt}");
}

/// Every paced entry: equal sample counts; ratios, fractions and the verdict from its own figures.
fn check_paced(paced: &[Value], ticks: u64) {
    for p in paced {
        let (bare, sched) = (&p["bare_ns"], &p["scheduler_ns"]);
        assert_eq!(bare["count"], ticks, "{p}");
        assert_eq!(sched["count"], ticks, "{p}");
        assert_eq!(p["ticks"], ticks, "{p}");
        for h in [bare, sched] {
            let f = |k: &str| h[k].as_u64().unwrap();
            assert!(f("p50") <= f("p99") && f("p99") <= f("max"), "{h}");
            // An absolute sleep never returns before its instant, and a wake-up takes time.
            assert!(f("max") > 0, "{h}");
        }
        for q in ["p50", "p99", "max"] {
            let want = sched[q].as_f64().unwrap() / bare[q].as_f64().unwrap().max(1.0);
            assert!((p["ratio"][q].as_f64().unwrap() / want - 1.0).abs() < 1e-12, "{p}");
        }
        let (misses, late) = (p["deadline_misses"].as_u64().unwrap(), p["late_solve_fallbacks"].as_u64().unwrap());
        let (mf, lf) = (misses as f64 / ticks as f64, late as f64 / ticks as f64);
        assert_eq!((p["miss_fraction"].as_f64(), p["late_solve_fraction"].as_f64()), (Some(mf), Some(lf)), "{p}");
        assert_eq!(p["runs_here"].as_bool(), Some(mf <= 0.005 && lf <= 0.01), "{p}");
        assert_eq!(p["dominant_miss_cause"].is_null(), misses == 0, "{p}");
        assert_eq!(p["dominant_late_solve_cause"].is_null(), late == 0, "{p}");
    }
}

#[test]
fn bench_loop_measures_every_period_asked_for_in_order_and_plots_them() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["bench", "loop", "--ticks", "20", "--periods-ms", "100,10,2", "--json", "--out", dir.path().to_str().unwrap()];
    let r = json(&finepoint(&args));
    let paced = r["paced"].as_array().unwrap();
    let periods: Vec<f64> = paced.iter().map(|p| p["period_ms"].as_f64().unwrap()).collect();
    assert_eq!(periods, [100.0, 10.0, 2.0]);
    check_paced(paced, 20);
    let svg = std::fs::read_to_string(dir.path().join("bench_loop.svg")).unwrap();
    for p in paced {
        let label = format!("{} missed, {} late", p["deadline_misses"], p["late_solve_fallbacks"]);
        assert!(svg.contains(&label), "bench_loop.svg lacks {label:?}");
    }
}

/// Check one process's `realtime` report against what this machine permits.
fn assert_truthful(who: &str, got: &Value, fifo_ok: bool, lock_ok: bool) {
    match fifo_ok {
        true => {
            assert_eq!(got["sched_fifo"]["status"], "got", "{who}: {got}");
            // The nodes one below the scheduler, so they never hold off a release.
            assert_eq!(got["fifo_priority"], if who == "scheduler" { 40 } else { 39 }, "{who}: {got}");
        }
        false => {
            assert_eq!(got["sched_fifo"]["status"], "refused", "{who}: {got}");
            assert!(got["sched_fifo"]["error"].as_str().unwrap().contains("EPERM"), "{who}: {got}");
            assert!(got["fifo_priority"].is_null());
        }
    }
    let lock = got["mlockall"]["status"].as_str().unwrap();
    if lock_ok {
        // Permitted here; refused only for the documented limit reason.
        assert!(lock == "got" || got["mlockall"]["error"].as_str().unwrap().contains("RLIMIT_MEMLOCK"), "{who}: {got}");
    } else {
        assert_eq!(lock, "refused", "{who}: {got}");
        assert!(got["mlockall"]["error"].as_str().is_some_and(|e| !e.is_empty()), "{who}: {got}");
    }
    // 1 ns asked for; the kernel reads 0 for a SCHED_FIFO thread.
    assert!(got["timer_slack_ns"].as_u64().unwrap() <= 1, "{who}: {got}");
}

#[test]
fn bench_loop_realtime_says_what_each_process_got() {
    let r = json(&finepoint(&[BENCH, &["--realtime"]].concat()));
    let rt = &r["realtime"];
    assert_eq!(rt["requested"], true);
    let (fifo_ok, lock_ok) = (fifo_permitted(), mlockall_permitted());
    assert_truthful("scheduler", rt, fifo_ok, lock_ok);
    let nodes = rt["nodes"].as_object().unwrap();
    assert_eq!(nodes.keys().collect::<Vec<_>>(), ["controller", "estimator"], "{rt}");
    for (name, got) in nodes {
        assert_truthful(name, got, fifo_ok, lock_ok);
    }
    assert_eq!(r["paced"][0]["scheduler_ns"]["count"], 20);
}

/// `setpriv`, if installed, and whether this process may drop capabilities with it.
fn setpriv_drop() -> Option<Vec<&'static str>> {
    let args = vec!["--inh-caps", "-sys_nice,-ipc_lock", "--bounding-set", "-sys_nice,-ipc_lock"];
    let ok = Command::new("setpriv").args(&args).arg("true").status().is_ok_and(|s| s.success());
    ok.then_some(args)
}

#[test]
fn refused_settings_are_reported_as_refused_and_the_run_goes_on() {
    let Some(drop) = setpriv_drop() else {
        eprintln!("setpriv unavailable: the refusal path is not exercised here");
        return;
    };
    let o = Command::new("setpriv")
        .args(&drop)
        .arg(env!("CARGO_BIN_EXE_finepoint"))
        .args(BENCH)
        .arg("--realtime")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let r = json(&o);
    let rt = &r["realtime"];
    assert_eq!(rt["requested"], true);
    // Without CAP_SYS_NICE (and RLIMIT_RTPRIO 0) SCHED_FIFO is EPERM; without
    // CAP_IPC_LOCK mlockall is refused (EPERM, ENOMEM or the limit reason).
    let limited = unsafe {
        let mut l = libc::rlimit { rlim_cur: 0, rlim_max: 0 };
        libc::getrlimit(libc::RLIMIT_RTPRIO, &mut l);
        l.rlim_cur == 0
    };
    if !limited {
        eprintln!("RLIMIT_RTPRIO permits SCHED_FIFO without CAP_SYS_NICE: only mlockall is checked");
    }
    for (name, got) in
        std::iter::once(("scheduler", rt)).chain(rt["nodes"].as_object().unwrap().iter().map(|(n, v)| (n.as_str(), v)))
    {
        if limited {
            assert_eq!(got["sched_fifo"]["status"], "refused", "{name}: {got}");
            assert!(got["sched_fifo"]["error"].as_str().unwrap().contains("EPERM"), "{name}: {got}");
            assert!(got["timer_slack_ns"].as_u64().unwrap() == 1, "{name}: {got}");
        }
        let memlock_unlimited = unsafe {
            let mut l = libc::rlimit { rlim_cur: 0, rlim_max: 0 };
            libc::getrlimit(libc::RLIMIT_MEMLOCK, &mut l);
            l.rlim_cur == libc::RLIM_INFINITY
        };
        if !memlock_unlimited {
            assert_eq!(got["mlockall"]["status"], "refused", "{name}: {got}");
        }
    }
    assert_eq!(rt["nodes"].as_object().unwrap().len(), 2, "{rt}");
    assert_eq!(r["paced"][0]["scheduler_ns"]["count"], 20);
}

/// The scheduling policy of a live process (field 41 of /proc/<pid>/stat).
fn policy(pid: u32) -> Option<i32> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    stat.rsplit_once(')')?.1.split_whitespace().nth(38)?.parse().ok()
}

fn children(pid: u32) -> Vec<u32> {
    let path = format!("/proc/{pid}/task/{pid}/children");
    std::fs::read_to_string(path).unwrap_or_default().split_whitespace().filter_map(|p| p.parse().ok()).collect()
}

/// A paced run with `--realtime`: the policy of the live node processes, read
/// from /proc while the run goes, matches what summary.json says they got.
#[test]
fn run_realtime_summary_matches_the_live_processes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_finepoint"))
        .args(["run", "configs/paper-demo.toml", "--set", "clock.duration_s=40", "--mode", "paced", "--speedup", "20"])
        .args(["--realtime", "--json", "--out", out])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    // Watch the nodes' policies while the run goes (it lasts about 2 s).
    let mut seen: std::collections::BTreeMap<u32, i32> = Default::default();
    while child.try_wait().unwrap().is_none() {
        for c in children(pid) {
            if let Some(p) = policy(c) {
                let e = seen.entry(c).or_insert(p);
                *e = (*e).max(p);
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let o = child.wait_with_output().unwrap();
    let s = json(&o);
    let rt = &s["realtime"];
    assert_eq!(rt["requested"], true);
    let nodes = rt["nodes"].as_object().unwrap();
    assert_eq!(nodes.len(), 2, "{rt}");
    for (name, got) in nodes {
        let node_pid = s["processes"][name].as_u64().unwrap() as u32;
        let live = seen.get(&node_pid).copied();
        assert!(live.is_some(), "{name} (pid {node_pid}) never seen among {seen:?}");
        let fifo = got["sched_fifo"]["status"] == "got";
        assert_eq!(live == Some(libc::SCHED_FIFO), fifo, "{name}: /proc says policy {live:?}, summary says {got}");
    }
    assert_truthful("scheduler", rt, fifo_permitted(), mlockall_permitted());
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(&summary["realtime"], rt);
}

#[test]
fn run_without_realtime_says_not_requested_in_json_and_text() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let args = ["run", "configs/paper-demo.toml", "--set", "clock.duration_s=5", "--transport", "inproc", "--out", out];
    let o = finepoint(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("realtime                  not requested"), "{text}");
    let s: Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    let rt = &s["realtime"];
    assert_eq!(rt["requested"], false);
    assert_eq!(rt["sched_fifo"]["status"], "not_requested");
    assert_eq!(rt["timer_slack_ns"].as_u64().unwrap(), own_timer_slack_ns());
    let o = finepoint(&[&args[..], &["--realtime"]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("realtime (--realtime)     scheduler: timer slack"), "{text}");
    assert!(text.contains("threads of the scheduler process"), "{text}");
}

#[test]
fn bad_bench_loop_options_are_usage_errors_naming_the_option() {
    for (args, name) in
        [(["--ticks", "3"], "--ticks"), (["--periods-ms", "0"], "--periods-ms"), (["--periods-ms", "5,nan"], "--periods-ms")]
    {
        let o = finepoint(&[&["bench", "loop"], &args[..]].concat());
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains(name), "{}", String::from_utf8_lossy(&o.stderr));
    }
}
