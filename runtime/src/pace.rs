//! A paced run's schedule, in wall-clock nanoseconds: shared by the
//! scheduler, which releases tick k at t₀ + k·period and judges its
//! command against t₀ + k·period + deadline, and by the controller node,
//! which gives each solve the time left to that deadline less the publish
//! margin ([`crate::nodes::SolveDeadline`]). Same integers on both sides.
//!
//! ```
//! use finepoint_runtime::pace::Pace;
//! use finepoint_runtime::scenario::load_scenario;
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../configs/paper-demo.toml");
//! let scn = load_scenario(path.as_ref()).unwrap();
//! // Its 1 s period run 100× faster than real time: 10 ms ticks, the command
//! // due half a period after its release, 200 µs of it kept for the publish.
//! let p = Pace::new(&scn, 100.0);
//! assert_eq!((p.period_ns, p.deadline_ns, p.margin_ns), (10_000_000, 5_000_000, 200_000));
//! ```

use crate::scenario::Scenario;

/// The wall-clock schedule of a paced run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pace {
    /// Wall-clock length of a tick: `clock.period_s` / speedup, ns.
    pub period_ns: u64,
    /// The command's deadline after its tick's scheduled release:
    /// `timing.deadline_fraction` of the period, ns.
    pub deadline_ns: u64,
    /// What the controller keeps back before the deadline for the LQR
    /// fallback, the publish and the hop to the scheduler
    /// (`timing.publish_margin_s`), ns.
    pub margin_ns: u64,
}

impl Pace {
    /// The schedule of `scn` run `speedup`× faster than real time.
    pub fn new(scn: &Scenario, speedup: f64) -> Self {
        let period_ns = (scn.clock.period_s / speedup * 1e9) as u64;
        Self {
            period_ns,
            deadline_ns: (period_ns as f64 * scn.timing.deadline_fraction) as u64,
            margin_ns: (scn.timing.publish_margin_s * 1e9).round() as u64,
        }
    }

    /// How long a solve may take at most when its estimate arrives
    /// `arrival_after_release_ns` after an on-time release: the deadline
    /// less that and the margin, ns (0 when nothing is left).
    pub fn solve_budget_ns(&self, arrival_after_release_ns: u64) -> u64 {
        self.deadline_ns.saturating_sub(self.margin_ns).saturating_sub(arrival_after_release_ns)
    }
}
