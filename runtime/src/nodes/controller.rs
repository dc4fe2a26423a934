//! The controller node: Estimate → MPC or LQR → Command. The solve is timed
//! here, around the call (components never read clocks). The law is built
//! from the flight model (believed inertia, assumed torque limit). With a
//! computational delay d (`timing.compute_delay_s`) the command of tick k
//! acts on [t_k + d, t_k+1 + d), so the node first predicts the state to
//! t_k + d under the command the actuator reports holding (carried in the
//! Estimate; the linear model, exact ZOH) and
//! solves from there: the control period is still the ZOH interval, so the
//! prediction makes the delayed loop the undelayed one shifted by d.
//!
//! With reaction wheels (the scenario's `kind = "reaction_wheels"` and an
//! Estimate that reports wheels, `wheel_count > 0`) the law's net body
//! torque is then turned into wheel motor torques and a magnetorquer dipole
//! by the flight model's [`WheelCommander`], so that
//! −Σ τ_j a_j + m × B̃ = `torque_b_nm`; with the ideal torquer both stay 0
//! and the Command is what it was without wheels.
//!
//! In a paced run ([`ControllerNode::with_pace`]) each solve must end by its
//! command's deadline less the publish margin ([`SolveDeadline`]), on
//! CLOCK_MONOTONIC lent to the MPC; a solve that reaches that budget, counted
//! from its own start, falls back to the LQR law (status `late_fallback`).
//! Without a pace (lockstep, direct calls) nothing is timed against a budget.

use super::deadline::{MonotonicClock, SolveDeadline};
use crate::pace::Pace;
use crate::scenario::Scenario;
use crate::transport::monotonic_ns;
use finepoint_controller::wheels::WheelCommander;
use finepoint_controller::{ControlInput, ControllerKind, Lqr, Mpc, MpcError, MpcStatus, PointingModel};
use finepoint_msgs::{status, Command, Estimate};
use finepoint_plant::frames::{attitude_error_rad, quat_from_wxyz};
use nalgebra::{Matrix3, SMatrix};
use nalgebra::{UnitQuaternion, Vector3};
use std::time::Instant;

enum Law {
    Mpc(Box<Mpc>),
    Lqr(Box<Lqr>),
}

/// The controller node.
pub struct ControllerNode {
    law: Law,
    q_target: UnitQuaternion<f64>,
    /// The model over the computational delay (None without one).
    delay_model: Option<PointingModel>,
    delay_s: f64,
    delay: std::time::Duration,
    delay_every: u64,
    /// Allocation and momentum dumping (reaction wheels only).
    wheels: Option<WheelCommander>,
    /// The law's per-axis torque limit, N·m.
    limit_nm: f64,
    /// The paced schedule (None: no solve budget).
    deadline: Option<SolveDeadline>,
}

impl ControllerNode {
    /// Build from a scenario (the MPC's solver is constructed here, once).
    pub fn from_scenario(scn: &Scenario) -> Result<Self, MpcError> {
        let flight = scn.flight_model()?;
        let model = PointingModel::new(&flight.inertia_b_kg_m2, scn.clock.period_s);
        let mut cfg = scn.controller.clone();
        cfg.torque_limit_nm = flight.torque_limit_nm;
        let delay_s = scn.timing.compute_delay_s;
        let delay_model = (delay_s > 0.0).then(|| PointingModel::new(&flight.inertia_b_kg_m2, delay_s));
        let wheels = flight.wheel_commander(&scn.controller)?;
        let law = match cfg.kind {
            ControllerKind::Mpc => Law::Mpc(Box::new(Mpc::new(&model, &cfg)?)),
            ControllerKind::Lqr => Law::Lqr(Box::new(Lqr::new(&model, &cfg)?)),
        };
        Ok(Self {
            law,
            q_target: scn.target.attitude(),
            delay_model,
            delay_s,
            delay: std::time::Duration::from_secs_f64(scn.timing.controller_delay_s),
            delay_every: scn.timing.controller_delay_every,
            wheels,
            limit_nm: cfg.torque_limit_nm,
            deadline: None,
        })
    }

    /// Pace the node: from now on each MPC solve must end by its command's
    /// deadline less the publish margin, on CLOCK_MONOTONIC (the budget is
    /// kept by the MPC with that clock lent to it).
    pub fn with_pace(mut self, pace: Pace) -> Self {
        if let Law::Mpc(m) = &mut self.law {
            m.set_solve_clock(std::sync::Arc::new(MonotonicClock));
        }
        self.deadline = Some(SolveDeadline::new(pace));
        self
    }

    /// The LQR law inside (the MPC's terminal cost and fallback, or the law
    /// itself): built from the flight model, so its gain tells which model.
    pub fn lqr(&self) -> &Lqr {
        match &self.law {
            Law::Mpc(m) => m.lqr(),
            Law::Lqr(l) => l,
        }
    }

    /// The wheel allocation and desaturation law (None with the ideal torquer).
    pub fn wheels(&self) -> Option<&WheelCommander> {
        self.wheels.as_ref()
    }

    /// Solver constructions so far (0 for LQR).
    pub fn solver_builds(&self) -> u32 {
        match &self.law {
            Law::Mpc(m) => m.solver_builds(),
            Law::Lqr(_) => 0,
        }
    }

    /// The input at t_k + d: state propagated under the command the actuator
    /// holds (`held_b_nm`, from its report — after a missed deadline not the
    /// controller's own last output) plus the estimated disturbance ramp
    /// (its mean over the delay), the disturbance estimate moved along its rate.
    fn predict_over_delay(&self, held_b_nm: &Vector3<f64>, inp: ControlInput) -> ControlInput {
        let Some(m) = &self.delay_model else { return inp };
        let d = self.delay_s;
        let net = held_b_nm + inp.torque_hat_b_nm + inp.torque_rate_hat_b_nm_s * (0.5 * d);
        let x: SMatrix<f64, 6, 1> = m.a * inp.state() + m.b * net;
        ControlInput {
            theta_err_rad: x.fixed_rows::<3>(0).into_owned(),
            omega_b_rad_s: x.fixed_rows::<3>(3).into_owned(),
            torque_hat_b_nm: inp.torque_hat_b_nm + inp.torque_rate_hat_b_nm_s * d,
            torque_rate_hat_b_nm_s: inp.torque_rate_hat_b_nm_s,
        }
    }

    /// The command that makes the body respond as the law's model expects:
    /// E⁻¹·u with E the estimate's torque effectiveness, clamped to the
    /// law's torque limit (unchanged when E is the identity or singular).
    fn compensate_effectiveness(&self, e: &Estimate, u: Vector3<f64>) -> Vector3<f64> {
        let eff = Matrix3::from_row_slice(&e.torque_effectiveness);
        if eff == Matrix3::identity() {
            return u;
        }
        match eff.try_inverse() {
            Some(inv) => (inv * u).map(|v| v.clamp(-self.limit_nm, self.limit_nm)),
            None => u,
        }
    }

    /// One tick, as a value (campaign direct calls, benches, tests).
    pub fn handle(&mut self, e: &Estimate) -> Command {
        let mut cmd = Command::default();
        self.handle_into(e, &mut cmd);
        cmd
    }

    /// One tick, written into `cmd` — over iceoryx2 the loaned
    /// shared-memory sample (`run_node`); every field is (re)set.
    pub fn handle_into(&mut self, e: &Estimate, cmd: &mut Command) {
        let start = Instant::now();
        *cmd = Command { tick: e.tick, t_ns: e.t_ns, status: status::LQR, ..Default::default() };
        if e.valid == 0 {
            cmd.status = status::NO_ESTIMATE;
            cmd.compute_ns = start.elapsed().as_nanos() as u64;
            return;
        }
        let held_b_nm = Vector3::from(e.actuator_command_b_nm);
        let inp = self.predict_over_delay(
            &held_b_nm,
            ControlInput {
                theta_err_rad: attitude_error_rad(&self.q_target, &quat_from_wxyz(e.q_bn)),
                omega_b_rad_s: Vector3::from(e.omega_b_rad_s),
                torque_hat_b_nm: Vector3::from(e.torque_b_nm),
                torque_rate_hat_b_nm_s: Vector3::from(e.torque_rate_b_nm_s),
            },
        );
        let end_by = self.deadline.as_mut().map(|d| d.solve_end_by_ns(e.tick, e.received_mono_ns, monotonic_ns()));
        let solve_start = Instant::now();
        let torque = match &mut self.law {
            Law::Mpc(mpc) => {
                let out = mpc.control_by(&inp, end_by);
                // The budget's own clock when it kept one (the verdict's time).
                cmd.solve_ns = out.solve_ns.unwrap_or_else(|| solve_start.elapsed().as_nanos() as u64);
                cmd.iterations = out.iterations;
                (cmd.status, cmd.fallback) = match out.status {
                    MpcStatus::Solved => (status::SOLVED, 0),
                    MpcStatus::AlmostSolved => (status::ALMOST_SOLVED, 0),
                    MpcStatus::Fallback => (status::FAILED, 1),
                    MpcStatus::LateFallback => (status::LATE_FALLBACK, 1),
                    MpcStatus::FastPath => (status::FAST_PATH, 0),
                };
                out.torque_b_nm
            }
            Law::Lqr(lqr) => {
                let u = lqr.control(&inp);
                cmd.solve_ns = solve_start.elapsed().as_nanos() as u64;
                u
            }
        };
        let torque = self.compensate_effectiveness(e, torque);
        cmd.torque_b_nm = torque.into();
        if let Some(w) = self.wheels.as_ref().filter(|_| e.wheel_count > 0) {
            let field = Vector3::from(e.magnetic_field_b_t);
            let omega = Vector3::from(e.omega_b_rad_s);
            let c = w.command(&torque, &e.wheel_speed_rad_s, &field, e.magnetic_field_valid != 0, &omega);
            cmd.wheel_torque_nm = c.wheel_torque_nm;
            cmd.torque_b_nm = c.achieved_b_nm.into();
            cmd.dipole_b_am2 = c.dipole_b_am2.into();
        }
        if !self.delay.is_zero() && e.tick % self.delay_every == 0 {
            // The test knob of [timing]: a deliberately slow controller.
            std::thread::sleep(self.delay);
        }
        cmd.compute_ns = start.elapsed().as_nanos() as u64;
    }
}
