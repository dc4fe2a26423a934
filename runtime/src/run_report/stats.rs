//! Running statistics of a closed-loop run: every finished tick goes
//! through [`RunStats::push`] once and is dropped, so a run's memory does
//! not grow with its length. The summary, a campaign trial's metrics, the
//! latency histograms and the determinism digest are all read from here.

use super::blame::Blamer;
use super::blame_summary::BlameSummary;
use super::digest::Digester;
use super::latency::Latency;
use super::metrics::{estimate_status, tick_metrics, TickMetrics, TruthFrame};
use crate::scenario::Scenario;
use crate::scheduler::TickRecord;
use finepoint_msgs::{rejected, status};
use finepoint_plant::constants::ARCSEC_RAD;
use hdrhistogram::Histogram;
use nalgebra::{UnitQuaternion, Vector3};

pub use super::accumulators::{Counts, FiniteMean, Rms, Settling, Window};

/// Everything a run reports, accumulated tick by tick.
pub struct RunStats {
    q_target: UnitQuaternion<f64>,
    target_n: Vector3<f64>,
    truth_frame: TruthFrame,
    period_s: f64,
    actuator_limit_nm: f64,
    prev_disturbance_b_nm: Option<Vector3<f64>>,
    /// Ticks pushed.
    pub ticks: u64,
    /// Every tick.
    pub whole: Window,
    /// After `[report] settled_after_s`.
    pub settled: Window,
    /// After a campaign's warm-up (equal to `whole` for a plain run).
    pub measured: Window,
    /// Line-of-sight error in the settled window, micro-arcseconds (percentiles).
    pub los_settled_uas: Histogram<u64>,
    /// Settling time against `[report] settle_threshold_arcsec`.
    pub settling: Settling,
    /// Ticks whose applied torque reached the actuator limit on some axis
    /// (reaction wheels: in which a wheel hit its torque or speed limit).
    pub saturated_ticks: u64,
    /// Σ over ticks of the mean squared LOS error over the tick's plant steps, rad².
    pub los_substep_sq_sum_rad2: f64,
    /// Largest commanded torque component, N·m.
    pub max_abs_torque_nm: f64,
    /// Status and gate counts.
    pub counts: Counts,
    /// Solve time around the controller call, ns.
    pub solve_ns: Histogram<u64>,
    /// Paced mode: each answered tick's solve budget as the scheduler
    /// reckons it — from the estimate's arrival at the controller to the
    /// command's deadline less `timing.publish_margin_s`, at most
    /// `controller.solve_time_limit_s` — ns.
    pub solve_budget_ns: Histogram<u64>,
    /// `timing.publish_margin_s`, ns.
    margin_ns: u64,
    /// `controller.solve_time_limit_s`, ns (u64::MAX: none).
    cap_ns: u64,
    /// Interior-point iterations.
    pub iterations: Histogram<u64>,
    /// 15-state NEES, over the ticks with an estimate of their own.
    pub nees: FiniteMean,
    /// Attitude-block NEES, over the same ticks.
    pub nees_attitude: FiniteMean,
    /// The determinism digest.
    pub digest: Digester,
    /// Latency histograms and deadline accounting.
    pub latency: Latency,
    /// The true star-tracker-to-telescope rotation vector, arcsec.
    pub alignment_true_arcsec: [f64; 3],
    /// The filter's alignment estimate at the last tick, arcsec.
    pub alignment_estimated_arcsec: [f64; 3],
    /// Its 1σ per axis at the last tick, arcsec.
    pub alignment_sigma_arcsec: [f64; 3],
    /// Splits late and missed ticks by cause.
    blamer: Blamer,
    /// The blame of late and missed ticks, by class.
    pub blame: BlameSummary,
    /// Reaction wheels only: speeds, zero crossings, saturation, momentum.
    pub wheels: Option<super::wheel_stats::WheelStats>,
}

/// The truth in the flight side's definitions for `scn`: the telescope's
/// true mount, and J_flight J_true⁻¹ (identity if either inertia is unusable,
/// which validation refuses before a run).
fn truth_frame(scn: &Scenario) -> TruthFrame {
    let map = match (scn.flight_model(), scn.true_spacecraft()) {
        (Ok(f), Ok(t)) => t.inertia_b_kg_m2.try_inverse().map(|inv| f.inertia_b_kg_m2 * inv),
        _ => None,
    };
    TruthFrame {
        telescope_mount: scn.sensor_mountings().telescope_misalignment,
        torque_map: map.unwrap_or_else(nalgebra::Matrix3::identity),
    }
}

impl RunStats {
    /// Statistics of a run of `scn` (its target, period, actuator limit and
    /// `[report]` settings); `measured_from_s` starts the measured window;
    /// `latency` receives the wall-clock timing.
    pub fn new(scn: &Scenario, measured_from_s: f64, latency: Latency) -> Self {
        Self {
            q_target: scn.target.attitude(),
            target_n: scn.target.direction_n(),
            truth_frame: truth_frame(scn),
            period_s: scn.clock.period_s,
            actuator_limit_nm: scn.actuator.ideal_torque_limit_nm(),
            prev_disturbance_b_nm: None,
            ticks: 0,
            whole: Window::from_s(0.0),
            settled: Window::from_s(scn.report.settled_after_s),
            measured: Window::from_s(measured_from_s),
            los_settled_uas: Histogram::new(3).expect("3 significant figures is valid"),
            settling: Settling { threshold_rad: scn.report.settle_threshold_arcsec * ARCSEC_RAD, below_since_ns: None },
            saturated_ticks: 0,
            los_substep_sq_sum_rad2: 0.0,
            max_abs_torque_nm: 0.0,
            counts: Counts::default(),
            solve_ns: Histogram::new(3).expect("3 significant figures is valid"),
            solve_budget_ns: Histogram::new(3).expect("3 significant figures is valid"),
            margin_ns: (scn.timing.publish_margin_s * 1e9).round() as u64,
            cap_ns: scn.controller.solve_time_limit_s.map_or(u64::MAX, |s| (s * 1e9).round() as u64),
            iterations: Histogram::new(3).expect("3 significant figures is valid"),
            nees: FiniteMean::default(),
            nees_attitude: FiniteMean::default(),
            digest: Digester::default(),
            latency,
            alignment_true_arcsec: {
                let m = scn.sensor_mountings();
                (m.telescope_misalignment.inverse() * m.star_tracker_misalignment).scaled_axis().map(|v| v / ARCSEC_RAD).into()
            },
            alignment_estimated_arcsec: [0.0; 3],
            alignment_sigma_arcsec: [0.0; 3],
            blamer: Blamer::default(),
            blame: BlameSummary::default(),
            wheels: (scn.actuator.kind == crate::scenario::ActuatorKind::ReactionWheels)
                .then(super::wheel_stats::WheelStats::default),
        }
    }

    /// Add one finished tick (in tick order); returns its metrics (with
    /// the blame of a late or missed tick).
    pub fn push(&mut self, r: &TickRecord) -> TickMetrics {
        let mut m = tick_metrics(r, &self.q_target, &self.target_n, &self.truth_frame, self.prev_disturbance_b_nm, self.period_s);
        m.blame = self.blamer.split(r);
        if let Some(b) = &m.blame {
            self.blame.add(b);
        }
        self.prev_disturbance_b_nm = Some(r.truth.disturbance_b_nm);
        self.ticks += 1;
        if r.estimate.valid != 0 {
            self.alignment_estimated_arcsec = r.estimate.star_tracker_alignment_rad.map(|v| v / ARCSEC_RAD);
            self.alignment_sigma_arcsec = r.estimate.star_tracker_alignment_sigma_rad.map(|v| v / ARCSEC_RAD);
        }
        let t_ns = r.sample.t_ns;
        for w in [&mut self.whole, &mut self.settled, &mut self.measured] {
            w.add(t_ns, &m);
        }
        if t_ns >= self.settled.from_ns && m.los_err_rad.is_finite() {
            self.los_settled_uas.record((m.los_err_rad / ARCSEC_RAD * 1e6).round() as u64).ok();
        }
        self.settling.add(t_ns, m.los_err_rad);
        if let Some(w) = self.wheels.as_mut() {
            // With wheels, the actuator's limits are the wheels'.
            w.push(r);
            self.saturated_ticks += u64::from(r.interval.wheel_saturated);
        } else {
            let limit = self.actuator_limit_nm * (1.0 - 1e-9);
            self.saturated_ticks += u64::from(r.applied_b_nm.iter().any(|u| u.abs() >= limit));
        }
        self.los_substep_sq_sum_rad2 += r.interval.los_err_sq_mean_rad2;
        self.max_abs_torque_nm = r.command.torque_b_nm.iter().fold(self.max_abs_torque_nm, |a, v| a.max(v.abs()));
        self.solve_ns.record(r.command.solve_ns.max(1)).ok();
        let (t, c) = (&r.timing, &r.command);
        if t.deadline_mono_ns > 0 && !t.missed && c.received_mono_ns > 0 {
            let budget = t.deadline_mono_ns.saturating_sub(self.margin_ns).saturating_sub(c.received_mono_ns);
            self.solve_budget_ns.record(budget.min(self.cap_ns).max(1)).ok();
        }
        self.iterations.record(u64::from(r.command.iterations)).ok();
        let c = &mut self.counts;
        match r.command.status {
            status::SOLVED => c.solved += 1,
            status::ALMOST_SOLVED => c.almost_solved += 1,
            status::FAILED => c.fallbacks += 1,
            status::LATE_FALLBACK => c.late_solve_fallbacks += 1,
            status::FAST_PATH => c.fast_path += 1,
            status::NO_ESTIMATE => c.no_estimate += 1,
            _ => {}
        }
        let bit = |b: u32| u64::from(r.estimate.rejected & b != 0);
        c.telescope_rejected += bit(rejected::TELESCOPE);
        c.star_tracker_rejected += bit(rejected::STAR_TRACKER);
        c.telescope_recovered += bit(rejected::TELESCOPE_RECOVERED);
        c.star_tracker_recovered += bit(rejected::STAR_TRACKER_RECOVERED);
        c.telescope_outliers += u64::from(r.truth.telescope_outlier);
        c.estimate_late += u64::from(m.estimate_status == estimate_status::LATE);
        c.estimate_never_arrived += u64::from(m.estimate_status == estimate_status::NEVER_ARRIVED);
        if m.has_estimate() {
            self.nees.add(m.nees);
            self.nees_attitude.add(m.nees_attitude);
        }
        self.digest.push(&r.sample, &r.estimate, &r.command);
        self.latency.record(r);
        m
    }

    /// The q-quantile of the settled window's LOS error, arcsec (NaN when
    /// empty): the histogram's bucket (3 significant figures), never above
    /// the window's exact maximum (a bucket's top edge can be).
    pub fn los_settled_quantile_arcsec(&self, q: f64) -> f64 {
        if self.los_settled_uas.is_empty() {
            f64::NAN
        } else {
            (self.los_settled_uas.value_at_quantile(q) as f64 / 1e6).min(self.settled.max_los_rad / ARCSEC_RAD)
        }
    }

    /// RMS line-of-sight error over every internal plant step, rad.
    pub fn rms_los_substep_rad(&self) -> f64 {
        (self.los_substep_sq_sum_rad2 / self.ticks.max(1) as f64).sqrt()
    }
}
