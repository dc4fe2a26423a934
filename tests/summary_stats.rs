//! The summary's streamed statistics equal the same figures computed
//! independently from every tick kept in memory: RMS windows by definition,
//! percentiles by nearest rank (the summary's histogram keeps 3 significant
//! figures), the exact maxima, the settling time by scanning backwards for
//! the last tick at or above the threshold, saturated ticks by comparing
//! with the actuator limit, and the solve-time extremes.

use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_runtime::commands::run::{execute, Transport};
use finepoint_runtime::scenario::load_scenario;
use finepoint_runtime::scheduler::Mode;
use std::path::Path;

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

fn nearest_rank(sorted: &[f64], q: f64) -> f64 {
    sorted[((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1]
}

#[test]
fn streamed_figures_equal_those_of_the_kept_ticks() {
    // The slew saturates its actuator and settles late; a 1″ threshold and a
    // 30 s settled window make every figure non-trivial.
    let mut scn = load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/slew.toml")).unwrap();
    scn.clock.duration_s = 400.0;
    scn.report.settled_after_s = 30.0;
    scn.report.settle_threshold_arcsec = 1.0;
    let o = execute(&scn, &Transport::Inproc, Mode::Lockstep).unwrap();
    let (s, p) = (&o.summary, &o.summary.pointing);
    let los: Vec<f64> = o.metrics.iter().map(|m| m.los_err_rad / ARCSEC_RAD).collect();
    let t_s: Vec<f64> = o.records.iter().map(|r| r.sample.t_ns as f64 / 1e9).collect();
    let settled: Vec<f64> = los.iter().zip(&t_s).filter(|(_, t)| **t >= 30.0).map(|(l, _)| *l).collect();
    assert_eq!(p.settled_ticks as usize, settled.len());
    assert!((s.rms_los_arcsec - rms(&los)).abs() <= 1e-12 * rms(&los));
    assert!((p.rms_los_arcsec - rms(&settled)).abs() <= 1e-12 * rms(&settled));
    let mut sorted = settled.clone();
    sorted.sort_by(f64::total_cmp);
    for (q, got) in [(0.95, p.p95_los_arcsec), (0.99, p.p99_los_arcsec)] {
        let want = nearest_rank(&sorted, q);
        assert!((got - want).abs() <= 2e-3 * want + 1e-6, "p{q}: {got} vs {want}");
    }
    assert_eq!(p.max_los_arcsec, *sorted.last().unwrap());
    assert!(p.p95_los_arcsec <= p.p99_los_arcsec && p.p99_los_arcsec <= p.max_los_arcsec, "{p:?}");
    assert_eq!(p.max_los_whole_arcsec, los.iter().copied().fold(f64::NAN, f64::max));
    // Settling: the tick after the last one at or above the threshold.
    let last_above = los.iter().rposition(|l| *l >= 1.0).expect("the slew starts far off");
    assert!(last_above > 5, "settles after {last_above} ticks");
    assert_eq!(p.settling_time_s, Some(t_s[last_above + 1]));
    let limit = scn.actuator.ideal_torque_limit_nm() * (1.0 - 1e-9);
    let saturated = o.records.iter().filter(|r| r.applied_b_nm.iter().any(|u| u.abs() >= limit)).count() as u64;
    assert!(saturated > 0, "the slew drives the actuator into its limit");
    assert_eq!(p.saturated_ticks, saturated);
    // Solve times: the histogram's maximum is within its 3 significant figures.
    let max_solve_us = o.records.iter().map(|r| r.command.solve_ns).max().unwrap() as f64 / 1e3;
    assert!((s.mpc.solve_us.max - max_solve_us).abs() <= 1e-3 * max_solve_us + 1e-3, "{} vs {max_solve_us}", s.mpc.solve_us.max);
    let mut solve: Vec<f64> = o.records.iter().map(|r| r.command.solve_ns.max(1) as f64 / 1e3).collect();
    solve.sort_by(f64::total_cmp);
    let p50 = nearest_rank(&solve, 0.5);
    assert!((s.mpc.solve_us.p50 - p50).abs() <= 2e-3 * p50 + 1e-3, "{} vs {p50}", s.mpc.solve_us.p50);
}

#[test]
fn a_percentile_never_exceeds_the_exact_maximum() {
    // paper-demo's first 120 s: the 3-significant-figure bucket of the
    // settled p99 has its top edge above the largest error (0.57344″ against
    // 0.57329″ before the clamp).
    let mut scn = load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml")).unwrap();
    scn.clock.duration_s = 120.0;
    let o = execute(&scn, &Transport::Inproc, Mode::Lockstep).unwrap();
    let p = &o.summary.pointing;
    assert_eq!(p.settled_ticks, 60);
    assert!(p.p95_los_arcsec <= p.p99_los_arcsec && p.p99_los_arcsec <= p.max_los_arcsec, "{p:?}");
}
