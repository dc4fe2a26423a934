//! The reaction wheels over a run: summary.json → `wheels`, and the
//! points of wheels.svg.

use super::span_trace::{keep_first, SpanTrace};
use crate::output::{OutputDir, OutputError};
use crate::plot::{RefLine, Series, PALETTE};
use crate::scheduler::TickRecord;
use crate::time_chart::LinearTimeChart;
use finepoint_plant::wheels::RPM_TO_RAD_S;
use serde::Serialize;
use std::path::PathBuf;

/// summary.json → `wheels` (only with reaction wheels).
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Default)]
pub struct WheelSummary {
    /// Largest |speed| of any wheel at any tick, rpm (true speed relative to the body).
    pub max_speed_rpm: f64,
    /// Sign changes of a wheel's speed between ticks, summed over the wheels
    /// (a tick at exactly 0 keeps the sign before it).
    pub zero_crossings: u64,
    /// Ticks in whose interval some wheel hit its torque or speed limit.
    pub saturated_ticks: u64,
    /// Largest share of a wheel's momentum capacity, max_j |Ω_j| / Ω_max
    /// over the ticks (1: a wheel at its speed limit).
    pub max_momentum_fraction: f64,
    /// The wheels' stored momentum at t = 0, |Σ J_w Ω_j a_j|, N·m·s.
    pub initial_momentum_nms: f64,
}

/// Accumulates [`WheelSummary`] tick by tick.
#[derive(Debug, Clone, Copy, Default)]
pub struct WheelStats {
    summary: WheelSummary,
    /// The last non-zero sign of each wheel's speed (0: none yet).
    sign: [i8; 4],
}

impl WheelStats {
    /// Add one tick of a run with `wheel_count` > 0.
    pub fn push(&mut self, r: &TickRecord) {
        let s = &mut self.summary;
        if r.sample.tick == 0 {
            s.initial_momentum_nms = r.truth.wheel_momentum_b_nms.norm();
        }
        let n = (r.sample.wheel_count as usize).min(4);
        for (j, w) in r.truth.wheel_speed_rad_s.iter().enumerate().take(n) {
            s.max_speed_rpm = s.max_speed_rpm.max(w.abs() / RPM_TO_RAD_S);
            let sign = if *w > 0.0 {
                1
            } else if *w < 0.0 {
                -1
            } else {
                0
            };
            if sign != 0 {
                if self.sign[j] != 0 && sign != self.sign[j] {
                    s.zero_crossings += 1;
                }
                self.sign[j] = sign;
            }
        }
        s.saturated_ticks += u64::from(r.interval.wheel_saturated);
        s.max_momentum_fraction = s.max_momentum_fraction.max(r.truth.wheel_momentum_fraction);
    }

    /// The summary so far.
    pub fn summary(&self) -> WheelSummary {
        self.summary
    }
}

/// The most points wheels.svg draws per wheel.
pub const MAX_WHEEL_POINTS: usize = 4_000;

/// The (t [s], speed [rpm]) points of wheels.svg, one trace per wheel,
/// thinned to every 2^k-th tick like pointing.svg ([`SpanTrace`]).
#[derive(Debug, Clone)]
pub struct WheelTrace {
    traces: Vec<SpanTrace>,
}

impl WheelTrace {
    /// Traces for `count` wheels.
    pub fn new(count: usize) -> Self {
        Self { traces: (0..count).map(|_| SpanTrace::new(MAX_WHEEL_POINTS, keep_first)).collect() }
    }

    /// Offer a tick's true speeds, rad/s.
    pub fn push(&mut self, t_s: f64, speed_rad_s: &[f64; 4]) {
        for (tr, w) in self.traces.iter_mut().zip(speed_rad_s) {
            tr.push((t_s, w / RPM_TO_RAD_S));
        }
    }

    /// Each wheel's kept points.
    pub fn series(&self) -> impl Iterator<Item = &[(f64, f64)]> {
        self.traces.iter().map(|t| t.points())
    }

    /// Ticks per point.
    pub fn span(&self) -> u64 {
        self.traces.first().map_or(1, |t| t.span())
    }

    /// wheels.svg: each wheel's speed against time, with the speed limit
    /// `limit_rpm` (±) dashed.
    pub fn plot(&self, title: &str, limit_rpm: f64, out: &OutputDir) -> Result<PathBuf, OutputError> {
        let title = match self.span() {
            1 => title.to_string(),
            n => format!("{title} (one tick in {n} shown)"),
        };
        let series = self
            .series()
            .enumerate()
            .map(|(j, p)| Series {
                name: format!("wheel {j}"),
                points: p.to_vec(),
                color: PALETTE[j % PALETTE.len()],
                dashed: false,
            })
            .collect();
        LinearTimeChart {
            title,
            y_label: "wheel speed relative to the body [rpm]".into(),
            series,
            hlines: vec![
                RefLine { at: limit_rpm, label: format!("+{limit_rpm} rpm limit") },
                RefLine { at: -limit_rpm, label: format!("−{limit_rpm} rpm limit") },
            ],
        }
        .write(out, "wheels.svg")
    }
}
