//! summary.json of a closed-loop run.

use super::metrics::TickMetrics;
use crate::scheduler::TickRecord;
use finepoint_msgs::status;
use finepoint_plant::constants::ARCSEC_RAD;
use hdrhistogram::Histogram;
use serde::Serialize;

/// Solve-time percentiles, µs.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SolveTimes {
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Maximum.
    pub max: f64,
}

/// How the controller's commands were obtained.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MpcSummary {
    /// Ticks solved to full accuracy.
    pub solved: u64,
    /// Ticks solved to reduced accuracy.
    pub almost_solved: u64,
    /// Ticks that fell back to LQR.
    pub fallbacks: u64,
    /// Solve time around the solver call (LQR: the law's evaluation).
    pub solve_us: SolveTimes,
    /// Median interior-point iterations.
    pub iterations_p50: f64,
}

/// Estimator consistency.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct EstimatorSummary {
    /// Mean 15-state NEES (expected 15 for a consistent filter).
    pub nees_mean: f64,
    /// Mean attitude-block NEES (expected 3).
    pub nees_attitude_mean: f64,
    /// RMS line-of-sight knowledge error after the settling time, arcsec.
    pub rms_los_knowledge_settled_arcsec: f64,
}

/// The run summary.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RunSummary {
    /// Scenario name.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// Transport used.
    pub transport: String,
    /// Ticks run.
    pub ticks: u64,
    /// Control law ("mpc" or "lqr").
    pub controller: String,
    /// RMS line-of-sight error, whole run, arcsec.
    pub rms_los_arcsec: f64,
    /// RMS line-of-sight error after the first 60 s, arcsec.
    pub rms_los_settled_arcsec: f64,
    /// RMS 3-axis attitude error, whole run, arcsec.
    pub rms_attitude_3axis_arcsec: f64,
    /// Largest commanded torque component, N·m.
    pub max_abs_torque_nm: f64,
    /// Controller statistics.
    pub mpc: MpcSummary,
    /// Estimator statistics.
    pub estimator: EstimatorSummary,
    /// SHA-256 of every message payload in order (timing excluded).
    pub digest: String,
    /// "lockstep" or "paced".
    pub mode: String,
    /// Process ids by node (all equal for inproc).
    pub processes: Processes,
    /// Where the processes ran (pinning), stated with every latency figure.
    pub placement: String,
    /// Latency histograms by name.
    pub latency: std::collections::BTreeMap<String, super::Percentiles>,
    /// Deadline accounting.
    pub deadline: super::DeadlineSummary,
}

/// Process ids by node.
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Eq, Default)]
pub struct Processes {
    /// The scheduler (plant and sensors).
    pub scheduler: u32,
    /// The estimator.
    pub estimator: u32,
    /// The controller.
    pub controller: u32,
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    if n == 0 {
        0.0
    } else {
        (s / n as f64).sqrt()
    }
}

/// Settling time excluded from the "settled" figures, s.
pub const SETTLE_S: f64 = 60.0;

impl RunSummary {
    /// Summarise a run.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        scenario: &str,
        seed: u64,
        transport: &str,
        controller: &str,
        records: &[TickRecord],
        metrics: &[TickMetrics],
        digest: String,
    ) -> Self {
        let settled_from = records.iter().position(|r| r.sample.t_ns as f64 * 1e-9 >= SETTLE_S).unwrap_or(records.len());
        let mut hist = Histogram::<u64>::new(3).expect("3 significant figures is valid");
        let mut iters = Histogram::<u64>::new(3).expect("valid");
        let (mut solved, mut almost, mut fallbacks) = (0, 0, 0);
        for r in records {
            hist.record(r.command.solve_ns.max(1)).ok();
            iters.record(u64::from(r.command.iterations)).ok();
            match r.command.status {
                status::SOLVED => solved += 1,
                status::ALMOST_SOLVED => almost += 1,
                status::FAILED => fallbacks += 1,
                _ => {}
            }
        }
        let us = |ns: u64| ns as f64 / 1e3;
        let mean = |v: &mut dyn Iterator<Item = f64>| {
            let (s, n) = v.filter(|x| x.is_finite()).fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
            if n == 0 {
                f64::NAN
            } else {
                s / n as f64
            }
        };
        Self {
            scenario: scenario.to_string(),
            seed,
            transport: transport.to_string(),
            ticks: records.len() as u64,
            controller: controller.to_string(),
            rms_los_arcsec: rms(metrics.iter().map(|m| m.los_err_rad)) / ARCSEC_RAD,
            rms_los_settled_arcsec: rms(metrics[settled_from..].iter().map(|m| m.los_err_rad)) / ARCSEC_RAD,
            rms_attitude_3axis_arcsec: rms(metrics.iter().map(|m| m.attitude_err_true_rad.norm())) / ARCSEC_RAD,
            max_abs_torque_nm: records.iter().flat_map(|r| r.command.torque_b_nm).fold(0.0, |m: f64, v| m.max(v.abs())),
            mpc: MpcSummary {
                solved,
                almost_solved: almost,
                fallbacks,
                solve_us: SolveTimes {
                    p50: us(hist.value_at_quantile(0.5)),
                    p99: us(hist.value_at_quantile(0.99)),
                    max: us(hist.max()),
                },
                iterations_p50: iters.value_at_quantile(0.5) as f64,
            },
            estimator: EstimatorSummary {
                nees_mean: mean(&mut metrics.iter().map(|m| m.nees)),
                nees_attitude_mean: mean(&mut metrics.iter().map(|m| m.nees_attitude)),
                rms_los_knowledge_settled_arcsec: rms(metrics[settled_from..]
                    .iter()
                    .map(|m| m.knowledge_err_rad.y.hypot(m.knowledge_err_rad.z)))
                    / ARCSEC_RAD,
            },
            digest,
            mode: String::new(),
            processes: Processes::default(),
            placement: String::new(),
            latency: Default::default(),
            deadline: super::DeadlineSummary { budget_ns: 0, misses: 0, worst_overrun_ns: 0 },
        }
    }
}
