//! The text `finepoint run` prints: its summary (summary.json says the same
//! in full) and whether it draws a progress line while it runs.

use crate::run_report::RunSummary;
use crate::scenario::Scenario;
use crate::scheduler::Mode;

/// Print the text summary of a run.
pub(super) fn print_summary(s: &RunSummary) {
    let transport = match s.transport.as_str() {
        "ipc" => "ipc (iceoryx2 shared memory, one process per node)",
        "inproc" => "inproc (threads in one process)",
        other => other,
    };
    println!("{} — {} ticks, {}, {} mode, seed {} — {}", s.scenario, s.ticks, s.controller_law, s.mode, s.seed, s.status);
    println!("  transport                 {transport}");
    if !s.external.is_empty() {
        println!("  external nodes            {} (the user's own processes, pids below)", s.external.join(", "));
    }
    if !s.overrides.is_empty() {
        println!("  overrides (--set)         {}", s.overrides.join("  "));
    }
    let t = &s.sensors.telescope;
    let origin = match (t.aperture_mm, t.mag_v, t.rate_hz) {
        (Some(d), Some(m), Some(r)) => format!("from the sensing budget: {d} mm aperture, m_V {m}, {r} Hz = 1/clock.period_s"),
        _ => "set directly (telescope.noise.sigma_arcsec)".to_string(),
    };
    println!("  telescope σ per axis      {:.4}″, {origin}", t.sigma_per_axis_arcsec);
    let g = &s.sensors.gyro;
    println!(
        "  gyro                      {} preset: ARW {:.4} °/√h, RRW {:.3e} rad/s^1.5, initial bias [{:.3}, {:.3}, {:.3}] °/h",
        g.preset,
        g.arw_deg_per_rthr,
        g.rrw_rad_per_s1p5,
        g.initial_bias_deg_per_h[0],
        g.initial_bias_deg_per_h[1],
        g.initial_bias_deg_per_h[2]
    );
    let p = &s.pointing;
    let settled = match p.settled_ticks {
        0 => format!("— (no tick after {} s)", p.settled_after_s),
        _ => format!("{:.4}″ (after {} s)", s.rms_los_settled_arcsec, p.settled_after_s),
    };
    println!("  RMS LOS error             {:.4}″ (whole run)   {settled}", s.rms_los_arcsec);
    if p.settled_ticks > 0 {
        println!(
            "  settled LOS error         p95 {:.4}″  p99 {:.4}″  max {:.4}″  ({} ticks; whole-run max {:.4}″)",
            p.p95_los_arcsec, p.p99_los_arcsec, p.max_los_arcsec, p.settled_ticks, p.max_los_whole_arcsec
        );
    } else {
        println!(
            "  LOS error, whole run      max {:.4}″ (no settled window: see [report] settled_after_s)",
            p.max_los_whole_arcsec
        );
    }
    match p.settling_time_s {
        Some(t) => {
            println!("  settling time             {t:.1} s (LOS below {}″ from then to the end)", p.settle_threshold_arcsec)
        }
        None => println!("  settling time             not settled: the last tick is at or above {}″", p.settle_threshold_arcsec),
    }
    println!("  RMS LOS error, every step {:.4}″ (between ticks included)", s.rms_los_substep_arcsec);
    println!("  RMS 3-axis attitude error {:.4}″", s.rms_attitude_3axis_arcsec);
    if p.settled_ticks > 0 {
        println!("  LOS knowledge (settled)   {:.4}″ RMS", s.estimator.rms_los_knowledge_settled_arcsec);
    }
    println!("  max |torque command|      {:.3e} N·m   {} ticks at the actuator limit", s.max_abs_torque_nm, p.saturated_ticks);
    let m = &s.mpc;
    if s.external.iter().any(|r| r == "controller") {
        println!(
            "  controller                external: its own solve_ns reports p50 {:.1} µs  p99 {:.1} µs  max {:.1} µs",
            m.solve_us.p50, m.solve_us.p99, m.solve_us.max
        );
    } else if s.controller == "lqr" {
        println!(
            "  controller                LQR law every tick (no QP to solve): p50 {:.1} µs  p99 {:.1} µs  max {:.1} µs",
            m.solve_us.p50, m.solve_us.p99, m.solve_us.max
        );
    } else {
        println!(
            "  controller                QP solved {}  almost solved {}  failed → LQR fallback {}  solve p50 {:.1} µs  p99 {:.1} µs  max {:.1} µs",
            m.solved, m.almost_solved, m.fallbacks, m.solve_us.p50, m.solve_us.p99, m.solve_us.max
        );
        if let Some(b) = &m.solve_budget_us {
            println!(
                "  late solve → LQR fallback {}  (solve budget p50 {:.1} µs, min {:.1} µs; slowest solve {:.1} µs)",
                m.late_solve_fallbacks, b.p50, b.min, m.solve_us.max
            );
        }
    }
    if m.no_estimate > 0 {
        println!("  no valid estimate         {} ticks (zero torque until the filter had one)", m.no_estimate);
    }
    println!(
        "  estimator NEES mean       {:.2} (15 states)  {:.2} (attitude, 3) — consistent: ≈ 15 and ≈ 3; far above: overconfident",
        s.estimator.nees_mean, s.estimator.nees_attitude_mean
    );
    let e = &s.estimator;
    println!(
        "  innovation gate           rejected telescope {}  star tracker {}  (outliers injected {})",
        e.rejected.telescope, e.rejected.star_tracker, e.telescope_outliers_injected
    );
    if e.estimate_late + e.estimate_never_arrived > 0 {
        println!(
            "  estimates not in time     {} arrived late (counted), {} never arrived (left out of the estimator's figures)",
            e.estimate_late, e.estimate_never_arrived
        );
    }
    println!(
        "  processes                 scheduler {}  estimator {}  controller {}",
        s.processes.scheduler, s.processes.estimator, s.processes.controller
    );
    println!("  placement                 {}", s.placement);
    print_realtime(&s.realtime);
    println!("  latency [µs]              {:>10} {:>10} {:>10} {:>10} {:>8}", "p50", "p99", "p99.9", "max", "count");
    for (name, p) in &s.latency {
        let us = |ns: u64| ns as f64 / 1e3;
        println!(
            "    {:<24}{:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>8}",
            name,
            us(p.p50_ns),
            us(p.p99_ns),
            us(p.p999_ns),
            us(p.max_ns),
            p.count
        );
    }
    let d = &s.deadline;
    if d.budget_ns > 0 {
        println!(
            "  deadline                  budget {:.1} µs after each scheduled release  misses {}",
            d.budget_ns as f64 / 1e3,
            d.misses
        );
        if d.misses > 0 {
            let listed: Vec<String> = d.missed_ticks_first.iter().map(u64::to_string).collect();
            let more = if d.misses as usize > listed.len() { ", …" } else { "" };
            println!(
                "    missed ticks            {}{more}  ({} arrived late, worst {:.1} µs past the deadline; {} never arrived)",
                listed.join(", "),
                d.late_arrivals,
                d.worst_overrun_ns as f64 / 1e3,
                d.never_arrived
            );
        }
        print_blame(&d.blame);
    } else {
        println!("  deadline                  none (lockstep waits for every command)");
    }
    println!("  digest                    {}", s.digest);
    for c in &s.requirements {
        let word = if c.passed { "met   " } else { "FAILED" };
        println!("  requirement {word}        {}", c.text());
    }
    for w in &s.warnings {
        println!("  warning                   {w}");
    }
    if let Some(why) = s.reason.as_ref().filter(|_| s.status == "failed") {
        println!("  verdict                   failed: {why}");
    }
}

/// The blame lines of the text summary: per class of late tick, the
/// dominant cause and how many ticks each cause dominated.
fn print_blame(b: &crate::run_report::BlameSummary) {
    use crate::run_report::CAUSES;
    for (name, c) in b.classes() {
        let Some(dominant) = c.dominant else { continue };
        let split: Vec<String> = CAUSES
            .iter()
            .filter(|k| c.dominant_ticks.get(**k) > 0)
            .map(|k| format!("{} {}", k.words(), c.dominant_ticks.get(*k)))
            .collect();
        println!(
            "    blame: {name:<22}{} ticks, dominant cause {} (ticks dominated: {})",
            c.ticks,
            dominant.words(),
            split.join(", ")
        );
    }
}

/// The `realtime` lines of the text summary.
fn print_realtime(r: &crate::process::realtime::RealtimeSummary) {
    if !r.requested {
        println!(
            "  realtime                  not requested (timer slack {} ns; --realtime asks for 1 ns, SCHED_FIFO, mlockall)",
            r.scheduler.timer_slack_ns
        );
        return;
    }
    println!("  realtime (--realtime)     scheduler: {}", r.scheduler.text());
    for (name, got) in &r.nodes {
        println!("    {name:<24}{}", got.text());
    }
    if r.nodes.is_empty() {
        println!("    nodes                   threads of the scheduler process: they inherit its settings");
    }
}

/// Plant steps above which a lockstep run shows its progress line (the
/// 600 s wheel scenarios at 1 ms: 600 000; paper-demo: 60 000, about a second).
const PROGRESS_PLANT_STEPS: u64 = 200_000;

/// Whether `run` draws a progress line on stderr (when it is a terminal):
/// every paced run (it takes its simulated time in wall-clock time), and a
/// lockstep run of many plant steps.
pub(super) fn shows_progress(scn: &Scenario, mode: Mode) -> bool {
    matches!(mode, Mode::Paced { .. }) || scn.ticks().saturating_mul(scn.clock.steps_per_tick() as u64) >= PROGRESS_PLANT_STEPS
}
