//! The controller node: Estimate → MPC or LQR → Command. The solve is timed
//! here, around the call (components never read clocks).

use crate::scenario::Scenario;
use finepoint_controller::{ControlInput, ControllerKind, Lqr, Mpc, MpcError, MpcStatus, PointingModel};
use finepoint_msgs::{status, Command, Estimate};
use finepoint_plant::frames::{attitude_error_rad, quat_from_wxyz};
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
    delay: std::time::Duration,
    delay_every: u64,
}

impl ControllerNode {
    /// Build from a scenario (the MPC's solver is constructed here, once).
    pub fn from_scenario(scn: &Scenario) -> Result<Self, MpcError> {
        let sc = scn.spacecraft.build()?;
        let model = PointingModel::new(&sc.inertia_b_kg_m2, scn.clock.period_s);
        let mut cfg = scn.controller.clone();
        cfg.torque_limit_nm = scn.actuator.torque_limit_nm;
        let law = match cfg.kind {
            ControllerKind::Mpc => Law::Mpc(Box::new(Mpc::new(&model, &cfg)?)),
            ControllerKind::Lqr => Law::Lqr(Box::new(Lqr::new(&model, &cfg)?)),
        };
        Ok(Self {
            law,
            q_target: scn.target.attitude(),
            delay: std::time::Duration::from_secs_f64(scn.timing.controller_delay_s),
            delay_every: scn.timing.controller_delay_every,
        })
    }

    /// Solver constructions so far (0 for LQR).
    pub fn solver_builds(&self) -> u32 {
        match &self.law {
            Law::Mpc(m) => m.solver_builds(),
            Law::Lqr(_) => 0,
        }
    }

    /// One tick.
    pub fn handle(&mut self, e: &Estimate) -> Command {
        let start = Instant::now();
        let mut cmd = Command { tick: e.tick, t_ns: e.t_ns, status: status::LQR, ..Default::default() };
        if e.valid == 0 {
            cmd.compute_ns = start.elapsed().as_nanos() as u64;
            return cmd;
        }
        let inp = ControlInput {
            theta_err_rad: attitude_error_rad(&self.q_target, &quat_from_wxyz(e.q_bn)),
            omega_b_rad_s: Vector3::from(e.omega_b_rad_s),
            torque_hat_b_nm: Vector3::from(e.torque_b_nm),
            torque_rate_hat_b_nm_s: Vector3::from(e.torque_rate_b_nm_s),
        };
        let solve_start = Instant::now();
        let torque = match &mut self.law {
            Law::Mpc(mpc) => {
                let out = mpc.control(&inp);
                cmd.solve_ns = solve_start.elapsed().as_nanos() as u64;
                cmd.iterations = out.iterations;
                (cmd.status, cmd.fallback) = match out.status {
                    MpcStatus::Solved => (status::SOLVED, 0),
                    MpcStatus::AlmostSolved => (status::ALMOST_SOLVED, 0),
                    MpcStatus::Fallback => (status::FAILED, 1),
                };
                out.torque_b_nm
            }
            Law::Lqr(lqr) => {
                let u = lqr.control(&inp);
                cmd.solve_ns = solve_start.elapsed().as_nanos() as u64;
                u
            }
        };
        cmd.torque_b_nm = torque.into();
        if !self.delay.is_zero() && e.tick % self.delay_every == 0 {
            // The test knob of [timing]: a deliberately slow controller.
            std::thread::sleep(self.delay);
        }
        cmd.compute_ns = start.elapsed().as_nanos() as u64;
        cmd
    }
}
