//! What `bench loop` reports: the JSON, the table, and bench_loop.svg.

use super::paced::{PacedJitter, LATE_SOLVE_FRACTION_OK, MISS_FRACTION_OK};
use crate::output::{OutputDir, OutputError};
use crate::plot::{LegendCorner, LogLogChart, RefLine, Series, PALETTE};
use crate::process::realtime::RealtimeSummary;
use serde::Serialize;
use std::path::PathBuf;

/// Lockstep throughput over one transport.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Throughput {
    /// `direct`, `inproc` or `ipc`.
    pub transport: String,
    /// Ticks run.
    pub ticks: u64,
    /// Wall time of the whole run, start-up and teardown included, s.
    pub wall_s: f64,
    /// Simulated ticks per wall-clock second, first to last finished tick.
    pub ticks_per_s: f64,
    /// Simulated seconds per wall-clock second (ticks_per_s × period_s).
    pub realtime_factor: f64,
}

/// The report (`--json` prints it).
#[derive(Debug, Clone, Serialize)]
pub struct BenchLoopReport {
    /// Scenario name.
    pub scenario: String,
    /// Simulated control period, s.
    pub period_s: f64,
    /// Ticks per lockstep run and samples per paced run / bare loop.
    pub ticks: u64,
    /// Lockstep throughput: direct, inproc, ipc.
    pub lockstep: Vec<Throughput>,
    /// The transport of the paced runs (`--paced-transport`).
    pub paced_transport: String,
    /// One paced run per `--periods-ms` entry, in the order given.
    pub paced: Vec<PacedJitter>,
    /// Where the processes ran.
    pub placement: String,
    /// What `--realtime` asked and got (the nodes: of the last paced run).
    pub realtime: RealtimeSummary,
}

/// The table `bench loop` prints.
pub fn table(rep: &BenchLoopReport) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let rt = &rep.realtime;
    let _ =
        writeln!(s, "bench loop — {}, {} ticks, control period {} s; {}", rep.scenario, rep.ticks, rep.period_s, rep.placement);
    match rt.requested {
        false => {
            let _ = writeln!(s, "  realtime: not requested (timer slack {} ns)", rt.scheduler.timer_slack_ns);
        }
        true => {
            let _ = writeln!(s, "  realtime: scheduler {}", rt.scheduler.text());
            for (n, g) in &rt.nodes {
                let _ = writeln!(s, "            {n} {}", g.text());
            }
        }
    }
    let _ = writeln!(s, "  lockstep     {:>12} {:>16} {:>10}", "ticks/s", "real-time ×", "wall [s]");
    for t in &rep.lockstep {
        let _ = writeln!(s, "    {:<10} {:>12.1} {:>16.1} {:>10.3}", t.transport, t.ticks_per_s, t.realtime_factor, t.wall_s);
    }
    let _ = writeln!(
        s,
        "  paced ({}): release jitter [µs] scheduler / bare loop, ratio; misses and late-solve fallbacks of {} ticks",
        rep.paced_transport, rep.ticks
    );
    let _ = writeln!(
        s,
        "    {:>9} {:>17} {:>17} {:>13} {:>7} {:>6}  verdict",
        "period ms", "p50 sched / bare", "p99 sched / bare", "ratio p50/p99", "misses", "late"
    );
    let us = |ns: u64| ns as f64 / 1e3;
    for p in &rep.paced {
        let (b, j, q) = (&p.bare_ns, &p.scheduler_ns, &p.ratio);
        let verdict = match (p.runs_here, p.dominant_miss_cause) {
            (true, _) => "runs here".to_string(),
            (false, Some(c)) => format!("does not run here (misses mostly: {})", c.words()),
            (false, None) => "does not run here (late-solve fallbacks)".to_string(),
        };
        let _ = writeln!(
            s,
            "    {:>9} {:>17} {:>17} {:>13} {:>7} {:>6}  {verdict}",
            p.period_ms,
            format!("{:.1} / {:.1}", us(j.p50), us(b.p50)),
            format!("{:.1} / {:.1}", us(j.p99), us(b.p99)),
            format!("{:.2} / {:.2}", q.p50, q.p99),
            p.deadline_misses,
            p.late_solve_fallbacks
        );
    }
    let _ = writeln!(
        s,
        "  a rate runs here when at most {} % of its ticks miss and at most {} % fall back as late solves",
        MISS_FRACTION_OK * 100.0,
        LATE_SOLVE_FRACTION_OK * 100.0
    );
    s
}

/// bench_loop.svg: release jitter (scheduler p50, p99, max; bare loop p50,
/// p99) against the period, with each period's deadline (deadline fraction ×
/// period, dashed) and a line per period labelled with its misses and
/// late-solve fallbacks.
pub fn write_svg(rep: &BenchLoopReport, deadline_fraction: f64, out: &OutputDir) -> Result<PathBuf, OutputError> {
    let us = |ns: u64| ns as f64 / 1e3;
    let curve = |i: usize, name: &str, dashed: bool, f: &dyn Fn(&PacedJitter) -> f64| Series {
        name: name.to_string(),
        points: rep.paced.iter().map(|p| (p.period_ms, f(p))).collect(),
        color: PALETTE[i % PALETTE.len()],
        dashed,
    };
    let chart = LogLogChart {
        title: format!(
            "{}: paced release jitter and deadline misses by period ({}, {} ticks each)",
            rep.scenario, rep.paced_transport, rep.ticks
        ),
        x_label: "wall-clock period [ms]".into(),
        y_label: "release lateness [µs]".into(),
        series: vec![
            curve(0, "scheduler p50", false, &|p| us(p.scheduler_ns.p50)),
            curve(1, "scheduler p99", false, &|p| us(p.scheduler_ns.p99)),
            curve(2, "scheduler max", false, &|p| us(p.scheduler_ns.max)),
            curve(3, "bare loop p50 (dashed)", true, &|p| us(p.bare_ns.p50)),
            curve(4, "bare loop p99 (dashed)", true, &|p| us(p.bare_ns.p99)),
            curve(5, "deadline after the release (dashed)", true, &|p| p.period_ms * 1e3 * deadline_fraction),
        ],
        vlines: rep
            .paced
            .iter()
            .map(|p| RefLine { at: p.period_ms, label: format!("{} missed, {} late", p.deadline_misses, p.late_solve_fallbacks) })
            .collect(),
        hlines: vec![],
    };
    LogLogChart::write_stacked(&[(&chart, LegendCorner::MiddleRight)], out, "bench_loop.svg")
}
