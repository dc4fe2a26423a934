//! summary.json of a closed-loop run.

use super::stats::RunStats;
use super::summary_parts::*;
use finepoint_plant::constants::ARCSEC_RAD;
use serde::Serialize;

/// The run summary.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RunSummary {
    /// "completed", "interrupted" (SIGINT/SIGTERM) or "failed"; the other
    /// figures cover the ticks finished before the end.
    pub status: String,
    /// Why the run did not complete (names the node when one is to blame),
    /// lost its guide star, or failed a requirement.
    pub reason: Option<String>,
    /// Each `[requirements]` key: its limit, what the run measured and
    /// whether it passed (empty without requirements).
    pub requirements: Vec<super::RequirementCheck>,
    /// What the run did that deserves a look without failing it (a mean
    /// NEES far outside the filter's consistency band).
    pub warnings: Vec<String>,
    /// Ticks finished when the run ended (equals `ticks`).
    pub tick_reached: u64,
    /// Scenario name.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// The `--set section.key=value` overrides the scenario was resolved with, in order.
    pub overrides: Vec<String>,
    /// Transport used.
    pub transport: String,
    /// Ticks run.
    pub ticks: u64,
    /// Control law ("mpc" or "lqr").
    pub controller: String,
    /// RMS line-of-sight error, whole run, arcsec.
    pub rms_los_arcsec: f64,
    /// RMS line-of-sight error after `[report] settled_after_s` (default 60 s),
    /// arcsec; null when no tick is that late.
    pub rms_los_settled_arcsec: f64,
    /// RMS line-of-sight error over every internal plant step (motion
    /// between ticks included: with reaction wheels, the imbalance and
    /// torque-noise jitter the ticks do not see), whole run, arcsec.
    pub rms_los_substep_arcsec: f64,
    /// RMS 3-axis attitude error, whole run, arcsec.
    pub rms_attitude_3axis_arcsec: f64,
    /// Largest commanded torque component, N·m.
    pub max_abs_torque_nm: f64,
    /// The pointing a user judges: settled percentiles, maximum, settling time.
    pub pointing: PointingSummary,
    /// What the sensors actually were (resolved from presets and budgets).
    pub sensors: SensorsSummary,
    /// The control law in words ("MPC (active-set QP, horizon 20)", "MPC (clarabel QP, fast preset, horizon 20)", "LQR (no QP)").
    pub controller_law: String,
    /// The true spacecraft the plant simulated.
    pub plant: InertiaSummary,
    /// What the estimator and controller were built from.
    pub flight_model: FlightModelSummary,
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
    /// Nodes served by the user's own processes (`--external`), not finepoint's.
    pub external: Vec<String>,
    /// Where the processes ran (pinning), stated with every latency figure.
    pub placement: String,
    /// `--realtime`: what was asked, and what each process got or was refused.
    pub realtime: crate::process::realtime::RealtimeSummary,
    /// Latency histograms by name.
    pub latency: std::collections::BTreeMap<String, super::Percentiles>,
    /// Deadline accounting, and the blame of late and missed ticks.
    pub deadline: DeadlineReport,
    /// Reaction wheels only (absent with the ideal torquer).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheels: Option<super::WheelSummary>,
    /// The star tracker's alignment to the telescope, true and estimated.
    pub star_tracker_alignment: AlignmentSummary,
}

/// summary.json → `deadline`: the accounting's keys, and `blame`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DeadlineReport {
    /// Budget, misses, late arrivals, worst overrun, missed ticks.
    #[serde(flatten)]
    pub accounting: super::DeadlineSummary,
    /// Where the time of the late and missed ticks went, by class.
    pub blame: super::BlameSummary,
}

impl std::ops::Deref for DeadlineReport {
    type Target = super::DeadlineSummary;
    fn deref(&self) -> &super::DeadlineSummary {
        &self.accounting
    }
}

impl RunSummary {
    /// Summarise a run from its running statistics.
    pub fn new(scenario: &str, seed: u64, transport: &str, controller: &str, stats: &RunStats) -> Self {
        let us = |ns: u64| ns as f64 / 1e3;
        let arcsec = |rad: f64| rad / ARCSEC_RAD;
        let c = &stats.counts;
        Self {
            status: "completed".to_string(),
            reason: None,
            requirements: Vec::new(),
            warnings: Vec::new(),
            tick_reached: stats.ticks,
            scenario: scenario.to_string(),
            seed,
            overrides: Vec::new(),
            transport: transport.to_string(),
            ticks: stats.ticks,
            controller: controller.to_string(),
            rms_los_arcsec: arcsec(stats.whole.los_rad.value_or(0.0)),
            rms_los_settled_arcsec: arcsec(stats.settled.los_rad.value_or(f64::NAN)),
            rms_los_substep_arcsec: arcsec(stats.rms_los_substep_rad()),
            rms_attitude_3axis_arcsec: arcsec(stats.whole.attitude_3axis_rad.value_or(0.0)),
            max_abs_torque_nm: stats.max_abs_torque_nm,
            pointing: PointingSummary {
                settled_after_s: stats.settled.from_ns as f64 / 1e9,
                settled_ticks: stats.settled.ticks,
                rms_los_arcsec: arcsec(stats.settled.los_rad.value_or(f64::NAN)),
                p95_los_arcsec: stats.los_settled_quantile_arcsec(0.95),
                p99_los_arcsec: stats.los_settled_quantile_arcsec(0.99),
                max_los_arcsec: arcsec(stats.settled.max_los_rad),
                max_los_whole_arcsec: arcsec(stats.whole.max_los_rad),
                settle_threshold_arcsec: arcsec(stats.settling.threshold_rad),
                settling_time_s: stats.settling.below_since_ns.map(|t| t as f64 / 1e9),
                saturated_ticks: stats.saturated_ticks,
            },
            sensors: SensorsSummary::default(),
            controller_law: String::new(),
            plant: InertiaSummary::default(),
            flight_model: FlightModelSummary::default(),
            mpc: MpcSummary {
                solved: c.solved,
                almost_solved: c.almost_solved,
                fallbacks: c.fallbacks,
                late_solve_fallbacks: c.late_solve_fallbacks,
                solve_budget_us: (!stats.solve_budget_ns.is_empty()).then(|| BudgetUs {
                    p50: us(stats.solve_budget_ns.value_at_quantile(0.5)),
                    min: us(stats.solve_budget_ns.min()),
                }),
                solve_time_limit_s: None,
                exact_fast_path: false,
                fast_path_taken: c.fast_path,
                no_estimate: c.no_estimate,
                accept_almost_solved: true,
                solve_us: SolveTimes {
                    p50: us(stats.solve_ns.value_at_quantile(0.5)),
                    p99: us(stats.solve_ns.value_at_quantile(0.99)),
                    max: us(stats.solve_ns.max()),
                },
                iterations_p50: stats.iterations.value_at_quantile(0.5) as f64,
            },
            estimator: EstimatorSummary {
                nees_mean: stats.nees.value(),
                nees_attitude_mean: stats.nees_attitude.value(),
                rms_los_knowledge_settled_arcsec: arcsec(stats.settled.los_knowledge_rad.value_or(f64::NAN)),
                rejected: Rejected { telescope: c.telescope_rejected, star_tracker: c.star_tracker_rejected },
                gate_recovered: Rejected { telescope: c.telescope_recovered, star_tracker: c.star_tracker_recovered },
                telescope_outliers_injected: c.telescope_outliers,
                estimate_late: c.estimate_late,
                estimate_never_arrived: c.estimate_never_arrived,
            },
            digest: stats.digest.hex(),
            mode: String::new(),
            processes: Processes::default(),
            external: Vec::new(),
            placement: String::new(),
            realtime: Default::default(),
            latency: stats.latency.summary(),
            deadline: DeadlineReport { accounting: stats.latency.deadline.clone(), blame: stats.blame.clone() },
            wheels: stats.wheels.as_ref().map(|w| w.summary()),
            star_tracker_alignment: AlignmentSummary {
                true_arcsec: stats.alignment_true_arcsec,
                estimated_arcsec: stats.alignment_estimated_arcsec,
                sigma_arcsec: stats.alignment_sigma_arcsec,
            },
        }
    }
}
