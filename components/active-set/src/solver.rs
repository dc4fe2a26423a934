//! The dual active-set iteration (Goldfarb–Idnani, in the least-distance
//! form DAQP uses) over the condensed problem's box rows.
//!
//! A working set W of box rows held at their bounds has multipliers
//! λ* = (D S_W D)⁻¹ (D g′_W − b_W) (D the rows' signs, +1 upper, −1 lower)
//! and inputs v′ = g′ − S_{:,W} D λ. From a dual-feasible λ ≥ 0 the
//! iteration either adds the most violated row (its λ starts at 0) or, when
//! λ* has a negative entry, steps towards λ* until the first entry reaches
//! zero and drops that row. The dual objective rises at every step, so no
//! working set repeats; it ends when v′ violates no row by more than the
//! tolerance. Each tick starts from the previous tick's final working set
//! shifted one step (the receding horizon), if that set is dual feasible,
//! else from the empty set (the LQR roll-out).
//!
//! (One file above 300 lines on purpose: the iteration, its warm start and
//! its step are one algorithm whose invariants the comments follow line by
//! line; split, the proof of the dual ascent would span files.)

use crate::condensed::Condensed;
use crate::factor::Factor;
use nalgebra::{SMatrix, Vector3};

/// Why a solve ended without a solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum SolveError {
    /// The iteration cap was reached.
    #[error("no solution within {iterations} iterations")]
    IterationLimit {
        /// Iterations done.
        iterations: u32,
    },
    /// The caller's stop callback said so (its time budget).
    #[error("stopped by the caller after {iterations} iterations")]
    Stopped {
        /// Iterations done.
        iterations: u32,
    },
    /// A violated row is (nearly) a combination of the working set's, or
    /// the data are not finite: the problem is degenerate or infeasible.
    #[error("degenerate or infeasible after {iterations} iterations")]
    Degenerate {
        /// Iterations done.
        iterations: u32,
    },
}

impl SolveError {
    /// Iterations done before it ended.
    pub fn iterations(self) -> u32 {
        match self {
            Self::IterationLimit { iterations } | Self::Stopped { iterations } | Self::Degenerate { iterations } => iterations,
        }
    }
}

/// A solve's result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Solved {
    /// Rows added or dropped.
    pub iterations: u32,
    /// Rows at a bound in the solution.
    pub active: usize,
    /// The solve began from the previous tick's (shifted) working set.
    pub warm_started: bool,
}

/// One box row at a bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Row {
    index: usize,
    upper: bool,
}

impl Row {
    fn sign(self) -> f64 {
        if self.upper {
            1.0
        } else {
            -1.0
        }
    }
}

/// The box-constrained MPC solver: everything it needs is allocated here.
#[derive(Debug, Clone)]
pub struct BoxMpc {
    cond: Condensed,
    g: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    v: Vec<f64>,
    work: Vec<Row>,
    warm: Vec<Row>,
    in_work: Vec<bool>,
    lambda: Vec<f64>,
    star: Vec<f64>,
    buf: Vec<f64>,
    factor: Factor,
}

impl BoxMpc {
    /// A solver for `cond`.
    pub fn new(cond: Condensed) -> Self {
        let m = 3 * cond.horizon;
        let z = || vec![0.0; m];
        Self {
            cond,
            g: z(),
            lo: z(),
            hi: z(),
            v: z(),
            work: Vec::with_capacity(m),
            warm: Vec::with_capacity(m),
            in_work: vec![false; m],
            lambda: Vec::with_capacity(m),
            star: z(),
            buf: z(),
            factor: Factor::with_capacity(m),
        }
    }

    /// The condensed problem.
    pub fn condensed(&self) -> &Condensed {
        &self.cond
    }

    /// Net torque v_k of the last solve, N·m.
    pub fn net_torque_b_nm(&self, k: usize) -> Vector3<f64> {
        Vector3::from_column_slice(&self.v[3 * k..3 * k + 3]) * self.cond.scale_nm
    }

    /// Forget the working set (the next solve starts cold).
    pub fn reset(&mut self) {
        self.warm.clear();
    }

    /// Solve from state `x0` with per-step bounds `bounds(k) = (lo, hi)` on
    /// the net torque v_k, N·m, within `max_iterations`; `stop` is asked
    /// before every iteration and ends the solve when it returns true.
    pub fn solve(
        &mut self,
        x0: &SMatrix<f64, 6, 1>,
        bounds: impl Fn(usize) -> (Vector3<f64>, Vector3<f64>),
        max_iterations: u32,
        stop: &mut dyn FnMut() -> bool,
    ) -> Result<Solved, SolveError> {
        let s = self.cond.scale_nm;
        self.cond.roll_out(x0, &mut self.g);
        for k in 0..self.cond.horizon {
            let (lo, hi) = bounds(k);
            for i in 0..3 {
                (self.lo[3 * k + i], self.hi[3 * k + i]) = (lo[i] / s, hi[i] / s);
            }
        }
        if !(self.g.iter().chain(&self.lo).chain(&self.hi).all(|v| v.is_finite())) {
            return Err(SolveError::Degenerate { iterations: 0 });
        }
        let warm_started = self.start_warm();
        let mut iterations = 0;
        loop {
            if iterations >= max_iterations {
                return Err(SolveError::IterationLimit { iterations });
            }
            if stop() {
                return Err(SolveError::Stopped { iterations });
            }
            iterations += 1;
            self.solve_star();
            let m = self.work.len();
            if self.star[..m].iter().all(|l| *l >= 0.0) {
                self.lambda.copy_from_slice(&self.star[..m]);
                self.primal();
                match self.most_violated() {
                    None => break,
                    Some(row) => {
                        if !self.push(row) {
                            return Err(SolveError::Degenerate { iterations });
                        }
                        self.lambda.push(0.0);
                    }
                }
            } else {
                self.step_and_drop();
            }
        }
        self.warm.clear();
        self.warm.extend_from_slice(&self.work);
        Ok(Solved { iterations, active: self.work.len(), warm_started })
    }

    /// Begin from the last working set shifted one step, if its multipliers
    /// are all non-negative; else from the empty set. True when warm.
    fn start_warm(&mut self) -> bool {
        self.clear_work();
        // Taken out and put back: its capacity is kept, nothing allocates.
        let mut warm = std::mem::take(&mut self.warm);
        let mut ok = true;
        for r in warm.iter().filter(|r| r.index >= 3) {
            let row = Row { index: r.index - 3, upper: r.upper };
            if !self.push(row) {
                ok = false;
                break;
            }
        }
        warm.clear();
        self.warm = warm;
        if ok && !self.work.is_empty() {
            self.solve_star();
            let m = self.work.len();
            if self.star[..m].iter().all(|l| *l >= 0.0) {
                self.lambda.extend_from_slice(&self.star[..m]);
                return true;
            }
        }
        self.clear_work();
        false
    }

    /// Empty the working set, its factor and multipliers.
    fn clear_work(&mut self) {
        for r in self.work.drain(..) {
            self.in_work[r.index] = false;
        }
        self.factor.clear();
        self.lambda.clear();
    }

    /// Append `row` to the working set and its factor; false if dependent.
    fn push(&mut self, row: Row) -> bool {
        let gram = &self.cond.gram;
        for (i, w) in self.work.iter().enumerate() {
            self.buf[i] = w.sign() * row.sign() * gram[(w.index, row.index)];
        }
        let m = self.work.len();
        if !self.factor.push(&mut self.buf[..m], gram[(row.index, row.index)]) {
            return false;
        }
        self.work.push(row);
        self.in_work[row.index] = true;
        true
    }

    /// λ* for the working set, into `star`.
    fn solve_star(&mut self) {
        for (i, w) in self.work.iter().enumerate() {
            let (g, b) = if w.upper { (self.g[w.index], self.hi[w.index]) } else { (-self.g[w.index], -self.lo[w.index]) };
            self.star[i] = g - b;
        }
        let m = self.work.len();
        self.factor.solve(&mut self.star[..m]);
    }

    /// v′ = g′ − S_{:,W} D λ.
    fn primal(&mut self) {
        self.v.copy_from_slice(&self.g);
        let gram = &self.cond.gram;
        for (w, l) in self.work.iter().zip(&self.lambda) {
            let f = w.sign() * l;
            if f == 0.0 {
                continue;
            }
            for (r, v) in self.v.iter_mut().enumerate() {
                *v -= gram[(r, w.index)] * f;
            }
        }
    }

    /// The row outside the working set that v′ violates most beyond the
    /// tolerance (1e-9 of the bound's size, at least 1e-9 scaled units).
    fn most_violated(&self) -> Option<Row> {
        let mut best: Option<(f64, Row)> = None;
        for r in 0..self.v.len() {
            if self.in_work[r] {
                continue;
            }
            for (excess, bound, upper) in
                [(self.v[r] - self.hi[r], self.hi[r], true), (self.lo[r] - self.v[r], self.lo[r], false)]
            {
                let tol = 1e-9 * (1.0 + bound.abs());
                if excess > tol && best.is_none_or(|(e, _)| excess > e) {
                    best = Some((excess, Row { index: r, upper }));
                }
            }
        }
        best.map(|(_, row)| row)
    }

    /// Step λ towards λ* until the first entry reaches zero; drop its row.
    fn step_and_drop(&mut self) {
        let m = self.work.len();
        let (mut alpha, mut drop) = (f64::INFINITY, 0);
        for i in 0..m {
            if self.star[i] < 0.0 {
                let a = self.lambda[i] / (self.lambda[i] - self.star[i]);
                if a < alpha {
                    (alpha, drop) = (a, i);
                }
            }
        }
        for i in 0..m {
            self.lambda[i] += alpha * (self.star[i] - self.lambda[i]);
        }
        self.factor.remove(drop, &mut self.buf);
        let row = self.work.remove(drop);
        self.in_work[row.index] = false;
        self.lambda.remove(drop);
    }
}
