//! MPC on clarabel: the solver is built once; each tick only the constraint
//! right-hand side b (initial state and disturbance-shifted torque box)
//! is updated in place, then re-solved. The status is checked every tick and
//! a failed solve falls back to the LQR law, counted; so does a solve that
//! reaches its time limit (`[controller] solve_time_limit_s`, set from the
//! deadline budget in paced mode), counted apart as late. With
//! `exact_fast_path` the QP is skipped on ticks where the unconstrained
//! optimum is feasible (it is then the QP's solution). The last tick's whole
//! horizon is available, unclamped, through [`Mpc::raw_solution`].

mod fast_path;
mod qp;

pub use qp::{NotRigidBody, QpLayout};

use crate::config::{ControllerConfig, SolverPreset};
use crate::dare::DareError;
use crate::lqr::{ControlInput, Lqr};
use crate::model::PointingModel;
use clarabel::solver::{DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus};
use nalgebra::{SMatrix, Vector3};

/// Why an MPC could not be built.
#[derive(Debug, thiserror::Error)]
pub enum MpcError {
    /// The controller configuration is invalid.
    #[error(transparent)]
    Config(#[from] finepoint_plant::validate::ConfigError),
    /// The terminal-cost Riccati equation failed.
    #[error(transparent)]
    Dare(#[from] DareError),
    /// The pointing model lacks the structure the QP is written in.
    #[error(transparent)]
    Model(#[from] NotRigidBody),
    /// clarabel refused the problem.
    #[error("clarabel rejected the MPC problem: {0}")]
    Solver(String),
}

/// How one tick's command was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MpcStatus {
    /// Solved to full accuracy.
    Solved,
    /// Solved to reduced accuracy and used
    /// ([`ControllerConfig::accept_almost_solved`] is true).
    AlmostSolved,
    /// The solve failed (or was only almost solved and that is not
    /// accepted); the LQR law was applied.
    Fallback,
    /// The solve reached its time limit; the LQR law was applied.
    LateFallback,
    /// The exact fast path: the unconstrained optimum met every bound, so
    /// it is the QP's solution; no QP was solved.
    FastPath,
}

/// The QP solution of the last [`Mpc::control`] over the whole horizon,
/// unscaled to N·m and before the clamp that `control` applies to u₀.
///
/// It is whatever clarabel returned, also when the tick fell back to LQR
/// (then it need not satisfy anything). Interior-point solutions satisfy
/// the box only to the solver's feasibility tolerance: clarabel accepts a
/// primal residual ‖Az + s − b‖ up to `tol_feas` (1e-8 in the accurate
/// preset) times max(1, ‖b‖ + ‖z‖ + ‖s‖), in the QP's scaled units
/// (torques in `torque_ref_nm`, states in their Bryson references).
#[derive(Debug, Clone, PartialEq)]
pub struct RawHorizon {
    /// Net torque v_k = u_k + τ̂_k, k = 0 … N−1, body frame, N·m (the QP's
    /// decision variable).
    pub net_torque_b_nm: Vec<Vector3<f64>>,
    /// Command u_k = v_k − τ̂_k, k = 0 … N−1, body frame, N·m (τ̂_k the
    /// disturbance fed forward on step k): what the box constrains to
    /// |u_k,i| ≤ the torque limit.
    pub torque_b_nm: Vec<Vector3<f64>>,
    /// How the tick that produced it was classified.
    pub status: MpcStatus,
}

/// One tick's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpcOutput {
    /// The torque command (within the limit), N·m.
    pub torque_b_nm: Vector3<f64>,
    /// Interior-point iterations.
    pub iterations: u32,
    /// How the command was obtained.
    pub status: MpcStatus,
}

/// The model-predictive controller.
pub struct Mpc {
    layout: QpLayout,
    solver: DefaultSolver<f64>,
    lqr: Lqr,
    b: Vec<f64>,
    limit_nm: f64,
    dt_s: f64,
    settings: DefaultSettings<f64>,
    accept_almost_solved: bool,
    /// clarabel's `time_limit`, s (∞ without `solve_time_limit_s`).
    time_limit_s: f64,
    last: Option<(ControlInput, MpcStatus)>,
    builds: u32,
    fallbacks: u64,
    late_fallbacks: u64,
    fast_path: Option<fast_path::FastPath>,
    fast_path_taken: u64,
}

/// Construct a clarabel solver for `layout` with right-hand side `b`, and
/// count the construction in `builds` (the only place a solver is made).
fn build_solver(
    layout: &QpLayout,
    b: &[f64],
    settings: &DefaultSettings<f64>,
    builds: &mut u32,
) -> Result<DefaultSolver<f64>, MpcError> {
    let q = vec![0.0; layout.a.n];
    let solver = DefaultSolver::new(&layout.p, &q, &layout.a, b, &layout.cones, settings.clone())
        .map_err(|e| MpcError::Solver(format!("{e:?}")))?;
    *builds += 1;
    // clarabel's time limit compares the sum of its top-level timers, which
    // keeps the construction's "setup" time: clear it, so that the limit
    // applies to each solve alone (the "solve" timer restarts every solve).
    let mut solver = solver;
    if let Some(t) = solver.timers.as_mut() {
        t.reset_timer("setup");
    }
    if !solver.is_data_update_allowed() {
        return Err(MpcError::Solver("in-place data updates are not allowed (presolve or dropped zeros)".into()));
    }
    Ok(solver)
}

/// How a tick is classified from clarabel's status: `usable` says the
/// update succeeded and the first command is finite; `accept_almost`
/// is [`ControllerConfig::accept_almost_solved`]; `timed_out` says the
/// solve reached its time limit — a late fallback whatever the status
/// (clarabel relabels a timed-out iterate that meets its reduced
/// tolerances AlmostSolved, but the limit means "too late: use LQR").
fn classify(status: SolverStatus, usable: bool, accept_almost: bool, timed_out: bool) -> MpcStatus {
    match status {
        _ if timed_out => MpcStatus::LateFallback,
        SolverStatus::Solved if usable => MpcStatus::Solved,
        SolverStatus::AlmostSolved if usable && accept_almost => MpcStatus::AlmostSolved,
        SolverStatus::MaxTime => MpcStatus::LateFallback,
        _ => MpcStatus::Fallback,
    }
}

fn settings(cfg: &ControllerConfig) -> DefaultSettings<f64> {
    let mut s = DefaultSettingsBuilder::default().build().expect("default clarabel settings build");
    s.verbose = false;
    s.presolve_enable = false;
    s.max_iter = cfg.max_iterations;
    s.time_limit = cfg.solve_time_limit_s.unwrap_or(f64::INFINITY);
    // The QP is already scaled by its Bryson references (θ_ref, ω_ref,
    // u_ref), so clarabel's own Ruiz equilibration only costs iterations:
    // measured at N = 50, 7 instead of 9 and 1.3× faster, same command to 1e-15.
    s.equilibrate_enable = false;
    // The QP (equality dynamics, an input box, no state constraints) is
    // feasible for every state, so an infeasibility certificate can only be
    // a false alarm: with the default 1e-8 detection tolerances, large
    // errors (5° at ω_ref = 0.3″/s, 10° at 1″/s) were declared
    // PrimalInfeasible within 2–3 iterations and fell back to LQR. Far
    // below anything reachable, the check never fires; the iterates and so
    // every solved command are unchanged.
    s.tol_infeas_abs = 1e-14;
    s.tol_infeas_rel = 1e-14;
    match cfg.solver {
        SolverPreset::Accurate => {}
        SolverPreset::Fast => {
            // Chosen by the accuracy checks (components/controller/tests/
            // preset_accuracy.rs, tests/mpc_accuracy.rs): with gap and
            // feasibility tolerances of 1e-4 the applied torque stays within
            // 2e-6 of a tight solve's (relative) through saturation and 1e-7
            // along the scenarios' closed loops, in 5 iterations at N = 50
            // (tight: 9); looser still (1e-2) saves one more iteration but
            // leaves less margin where the box is only partly active.
            // Iterative refinement off: this QP is well scaled, and the
            // refinement's extra KKT solves were ~40 % of an iteration.
            s.tol_gap_abs = 1e-4;
            s.tol_gap_rel = 1e-4;
            s.tol_feas = 1e-4;
            s.iterative_refinement_enable = false;
        }
        SolverPreset::Tight => {
            s.tol_gap_abs = 1e-11;
            s.tol_gap_rel = 1e-11;
            s.tol_feas = 1e-11;
            s.tol_ktratio = 1e-9;
        }
    }
    s
}

impl Mpc {
    /// Build the QP and its solver once.
    pub fn new(model: &PointingModel, cfg: &ControllerConfig) -> Result<Self, MpcError> {
        cfg.validate().map_err(|e| e.under("controller"))?;
        let lqr = Lqr::new(model, cfg)?;
        let s_x = cfg.state_refs();
        let layout = QpLayout::new(model, cfg.horizon, &cfg.q(), &cfg.r(), &lqr.p, cfg.torque_ref_nm, s_x)?;
        let mut b = vec![0.0; layout.a.m];
        layout.fill_b(&mut b, &SMatrix::zeros(), |_| Vector3::zeros(), cfg.torque_limit_nm);
        let settings = settings(cfg);
        let mut builds = 0;
        let solver = build_solver(&layout, &b, &settings, &mut builds)?;
        let fast_path = if cfg.exact_fast_path {
            Some(fast_path::FastPath::new(model, &cfg.q(), &cfg.r(), &lqr.p, cfg.horizon).ok_or(DareError::Singular)?)
        } else {
            None
        };
        Ok(Self {
            layout,
            solver,
            lqr,
            b,
            limit_nm: cfg.torque_limit_nm,
            dt_s: model.dt_s,
            settings,
            accept_almost_solved: cfg.accept_almost_solved,
            time_limit_s: cfg.solve_time_limit_s.unwrap_or(f64::INFINITY),
            last: None,
            builds,
            fallbacks: 0,
            late_fallbacks: 0,
            fast_path,
            fast_path_taken: 0,
        })
    }

    /// How many clarabel solvers this controller has constructed, counted
    /// at each successful `DefaultSolver::new`: 1 after [`Mpc::new`], and
    /// it stays 1 — [`Mpc::control`] only updates b in place.
    pub fn solver_builds(&self) -> u32 {
        self.builds
    }

    /// Construct a fresh solver from the current QP data (counted in
    /// [`Mpc::solver_builds`]). Never needed in operation; it exists so that
    /// a test can show the count follows real constructions.
    #[doc(hidden)]
    pub fn rebuild_solver(&mut self) -> Result<(), MpcError> {
        self.solver = build_solver(&self.layout, &self.b, &self.settings, &mut self.builds)?;
        Ok(())
    }

    /// Ticks that fell back to LQR after a failed solve so far.
    pub fn fallbacks(&self) -> u64 {
        self.fallbacks
    }

    /// Ticks whose solve reached its time limit and fell back to LQR so far.
    pub fn late_fallbacks(&self) -> u64 {
        self.late_fallbacks
    }

    /// Ticks the exact fast path answered (no QP solved) so far.
    pub fn fast_path_taken(&self) -> u64 {
        self.fast_path_taken
    }

    /// The LQR law used as terminal cost and fallback.
    pub fn lqr(&self) -> &Lqr {
        &self.lqr
    }

    /// The last solve's QP solution over the whole horizon, before any
    /// clamp (`None` before the first [`Mpc::control`]).
    pub fn raw_solution(&self) -> Option<RawHorizon> {
        let (inp, status) = self.last?;
        let x = &self.solver.solution.x;
        let net: Vec<Vector3<f64>> = match (&self.fast_path, status) {
            (Some(f), MpcStatus::FastPath) => f.net_torque_b_nm.clone(),
            _ => (0..self.layout.horizon).map(|k| self.layout.net_torque_b_nm(x, k)).collect(),
        };
        let torque = net.iter().enumerate().map(|(k, v)| v - inp.disturbance_at(k, self.dt_s)).collect();
        Some(RawHorizon { net_torque_b_nm: net, torque_b_nm: torque, status })
    }

    /// Solve for this tick's command. The applied u₀ is clamped to the
    /// limit, which only trims the solver's feasibility tolerance (see
    /// [`RawHorizon`]).
    pub fn control(&mut self, inp: &ControlInput) -> MpcOutput {
        if let Some(u) = self.fast_path.as_mut().and_then(|f| f.solve(inp, self.limit_nm)) {
            self.fast_path_taken += 1;
            self.last = Some((*inp, MpcStatus::FastPath));
            return MpcOutput { torque_b_nm: u, iterations: 0, status: MpcStatus::FastPath };
        }
        self.solve_qp(inp)
    }

    /// Solve the QP for this tick's command, whether or not the fast path
    /// is enabled (what `bench mpc` and the fast path's test measure).
    pub fn solve_qp(&mut self, inp: &ControlInput) -> MpcOutput {
        let dt = self.dt_s;
        self.layout.fill_b(&mut self.b, &inp.state(), |k| inp.disturbance_at(k, dt), self.limit_nm);
        let updated = self.solver.update_b(&self.b).is_ok();
        if updated {
            self.solver.solve();
        }
        let sol = &self.solver.solution;
        let finite = sol.x.iter().take(3).all(|v| v.is_finite());
        let timed_out = updated && self.solver.info.solve_time >= self.time_limit_s;
        let status = classify(sol.status, updated && finite, self.accept_almost_solved, timed_out);
        let torque = if matches!(status, MpcStatus::Fallback | MpcStatus::LateFallback) {
            if status == MpcStatus::Fallback {
                self.fallbacks += 1;
            } else {
                self.late_fallbacks += 1;
            }
            self.lqr.control(inp)
        } else {
            let v0 = self.layout.net_torque_b_nm(&sol.x, 0);
            (v0 - inp.disturbance_at(0, dt)).map(|u| u.clamp(-self.limit_nm, self.limit_nm))
        };
        let iterations = sol.iterations;
        self.last = Some((*inp, status));
        MpcOutput { torque_b_nm: torque, iterations, status }
    }
}

#[cfg(test)]
mod tests {
    use super::{classify, MpcStatus, SolverStatus};

    #[test]
    fn almost_solved_is_used_only_when_accepted() {
        assert_eq!(classify(SolverStatus::AlmostSolved, true, true, false), MpcStatus::AlmostSolved);
        assert_eq!(classify(SolverStatus::AlmostSolved, true, false, false), MpcStatus::Fallback);
        assert_eq!(classify(SolverStatus::AlmostSolved, false, true, false), MpcStatus::Fallback);
        for accept in [true, false] {
            assert_eq!(classify(SolverStatus::Solved, true, accept, false), MpcStatus::Solved);
            assert_eq!(classify(SolverStatus::Solved, false, accept, false), MpcStatus::Fallback);
            for failed in [SolverStatus::MaxIterations, SolverStatus::NumericalError, SolverStatus::PrimalInfeasible] {
                assert_eq!(classify(failed, true, accept, false), MpcStatus::Fallback);
            }
            // A solve that reached its time limit is late, even when clarabel
            // relabelled the iterate AlmostSolved (or it just finished).
            for s in [SolverStatus::MaxTime, SolverStatus::AlmostSolved, SolverStatus::Solved] {
                assert_eq!(classify(s, true, accept, true), MpcStatus::LateFallback);
            }
        }
    }
}
