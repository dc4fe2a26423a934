//! Latency and jitter: hdrhistogram histograms (ns) of every hop, every
//! component's compute time, the end-to-end loop and tick-release jitter,
//! built from the messages' CLOCK_MONOTONIC stamps; their summary, the
//! HdrHistogram interchange log (latency.hgrm) and a percentile plot.

use crate::output::{OutputDir, OutputError};
use crate::plot::{LegendCorner, LogLogChart, RefLine, Series, PALETTE};
use crate::scheduler::TickRecord;
use hdrhistogram::serialization::interval_log::{IntervalLogWriterBuilder, Tag};
use hdrhistogram::serialization::V2DeflateSerializer;
use hdrhistogram::Histogram;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Duration;

/// Percentiles of one histogram, ns.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Percentiles {
    /// Samples.
    pub count: u64,
    /// Median.
    pub p50_ns: u64,
    /// 90th percentile.
    pub p90_ns: u64,
    /// 99th percentile.
    pub p99_ns: u64,
    /// 99.9th percentile.
    pub p999_ns: u64,
    /// Maximum.
    pub max_ns: u64,
}

/// Deadline accounting (paced mode; budget 0 in lockstep).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DeadlineSummary {
    /// Deadline after each tick's scheduled release, ns.
    pub budget_ns: u64,
    /// Ticks whose command missed the deadline (last command held).
    pub misses: u64,
    /// Missed commands that did arrive later (timestamped on arrival).
    pub late_arrivals: u64,
    /// Worst lateness of a command that arrived late, past its deadline
    /// (its tick's scheduled release plus `budget_ns`), ns (0 if none).
    pub worst_overrun_ns: u64,
    /// Missed commands that never arrived (misses − late_arrivals).
    pub never_arrived: u64,
    /// The first [`MISSED_TICKS_LISTED`] ticks whose command missed its deadline.
    pub missed_ticks_first: Vec<u64>,
}

/// How many missed ticks the summary lists by number.
pub const MISSED_TICKS_LISTED: usize = 20;

/// Names of the histograms, in report order.
pub const HISTOGRAMS: [&str; 9] = [
    "sensors_to_estimator",
    "estimator_to_controller",
    "controller_to_scheduler",
    "estimator_compute",
    "controller_compute",
    "controller_solve",
    "end_to_end",
    "release_jitter",
    "overrun",
];

/// The run's latency histograms.
pub struct Latency {
    /// By name.
    pub histograms: BTreeMap<&'static str, Histogram<u64>>,
    /// Deadline accounting.
    pub deadline: DeadlineSummary,
    /// Whether release jitter is measured (paced mode).
    paced: bool,
}

/// The time from stamp `earlier` to stamp `later`, ns: None when either
/// was never taken (0) or they are out of order.
pub fn hop_ns(later: u64, earlier: u64) -> Option<u64> {
    (later > 0 && earlier > 0 && later >= earlier).then(|| later - earlier)
}

fn put(h: &mut BTreeMap<&'static str, Histogram<u64>>, name: &str, ns: u64) {
    h.get_mut(name).expect("known histogram").saturating_record(ns.max(1));
}

fn new_hist() -> Histogram<u64> {
    Histogram::new_with_bounds(1, 3_600_000_000_000, 3).expect("bounds are valid")
}

impl Latency {
    /// Empty histograms; `budget_ns` is the paced deadline (0 = lockstep),
    /// `paced` whether release jitter is measured.
    pub fn new(budget_ns: u64, paced: bool) -> Self {
        Self {
            histograms: HISTOGRAMS.iter().map(|n| (*n, new_hist())).collect(),
            deadline: DeadlineSummary {
                budget_ns,
                misses: 0,
                late_arrivals: 0,
                worst_overrun_ns: 0,
                never_arrived: 0,
                missed_ticks_first: Vec::new(),
            },
            paced,
        }
    }

    /// Add one finished tick.
    pub fn record(&mut self, r: &TickRecord) {
        let h = &mut self.histograms;
        let rec = |h: &mut BTreeMap<&'static str, Histogram<u64>>, name: &str, later: u64, earlier: u64| {
            if let Some(ns) = hop_ns(later, earlier) {
                put(h, name, ns);
            }
        };
        let (s, e, c, t) = (&r.sample, &r.estimate, &r.command, &r.timing);
        if self.paced {
            put(h, "release_jitter", t.release_jitter_ns);
        }
        rec(h, "sensors_to_estimator", e.received_mono_ns, s.publish_mono_ns);
        if e.compute_ns > 0 {
            put(h, "estimator_compute", e.compute_ns);
        }
        if t.missed {
            self.deadline.misses += 1;
            if self.deadline.missed_ticks_first.len() < MISSED_TICKS_LISTED {
                self.deadline.missed_ticks_first.push(s.tick);
            }
            let late_ns = t.late_command_received_mono_ns;
            self.deadline.never_arrived += u64::from(late_ns == 0);
            if late_ns > 0 {
                // The command came after its deadline: its lateness and its loop time count.
                self.deadline.late_arrivals += 1;
                // Past the tick's own deadline (the scheduled release plus
                // the budget), however late the release itself was.
                let over = late_ns.saturating_sub(t.deadline_mono_ns);
                put(h, "overrun", over);
                self.deadline.worst_overrun_ns = self.deadline.worst_overrun_ns.max(over);
                rec(h, "end_to_end", late_ns, t.release_mono_ns);
            }
            return;
        }
        rec(h, "estimator_to_controller", c.received_mono_ns, e.publish_mono_ns);
        rec(h, "controller_to_scheduler", t.command_received_mono_ns, c.publish_mono_ns);
        rec(h, "end_to_end", t.command_received_mono_ns, t.release_mono_ns);
        if c.compute_ns > 0 {
            put(h, "controller_compute", c.compute_ns);
        }
        if c.solve_ns > 0 {
            put(h, "controller_solve", c.solve_ns);
        }
    }

    /// Percentiles of every non-empty histogram.
    pub fn summary(&self) -> BTreeMap<String, Percentiles> {
        self.histograms
            .iter()
            .filter(|(_, h)| !h.is_empty())
            .map(|(n, h)| {
                let p = |q| h.value_at_quantile(q);
                (
                    n.to_string(),
                    Percentiles {
                        count: h.len(),
                        p50_ns: p(0.5),
                        p90_ns: p(0.9),
                        p99_ns: p(0.99),
                        p999_ns: p(0.999),
                        max_ns: h.max(),
                    },
                )
            })
            .collect()
    }

    /// latency.hgrm: one tagged histogram per metric, HdrHistogram interchange log (V2, deflate).
    pub fn write_hgrm(&self, out: &OutputDir, run_s: f64) -> Result<PathBuf, OutputError> {
        let mut buf = Vec::new();
        let mut ser = V2DeflateSerializer::new();
        let path = out.path("latency.hgrm");
        let io_err = |e: String| OutputError::Plot { path: path.clone(), message: e };
        {
            let mut w = IntervalLogWriterBuilder::new()
                .add_comment("finepoint latency histograms, values in ns; one tagged interval per metric")
                .with_max_value_divisor(1.0)
                .begin_log_with(&mut buf, &mut ser)
                .map_err(|e| io_err(e.to_string()))?;
            for (name, h) in self.histograms.iter().filter(|(_, h)| !h.is_empty()) {
                w.write_histogram(h, Duration::ZERO, Duration::from_secs_f64(run_s), Tag::new(name))
                    .map_err(|e| io_err(format!("{e:?}")))?;
            }
        }
        out.write_bytes("latency.hgrm", &buf)
    }

    /// latency.svg: latency against percentile (x = 1/(1−q)), the deadline
    /// marked, legends in the upper left (the tails are on the right); in
    /// paced mode release jitter (and the overrun of late commands) in a
    /// panel of its own below.
    pub fn write_svg(&self, out: &OutputDir, title: &str) -> Result<PathBuf, OutputError> {
        let series = |names: &[&str]| -> Vec<Series> {
            names
                .iter()
                .enumerate()
                .filter_map(|(i, name)| {
                    let h = self.histograms.get(name).filter(|h| !h.is_empty())?;
                    let points = (0..=40)
                        .map(|j| 1.0 - 10f64.powf(-(j as f64) / 10.0))
                        .map(|q| (1.0 / (1.0 - q).max(1e-4), h.value_at_quantile(q.min(0.9999)) as f64 / 1e3))
                        .collect();
                    Some(Series { name: name.replace('_', " "), points, color: PALETTE[i % PALETTE.len()], dashed: false })
                })
                .collect()
        };
        let hlines = if self.deadline.budget_ns > 0 {
            vec![RefLine { at: self.deadline.budget_ns as f64 / 1e3, label: "deadline".into() }]
        } else {
            vec![]
        };
        let x_label = "1 / (1 − percentile)   (10 = p90, 100 = p99, 1000 = p99.9)".to_string();
        let hops = LogLogChart {
            title: title.to_string(),
            x_label: x_label.clone(),
            y_label: "latency [µs]".into(),
            series: series(&[
                "sensors_to_estimator",
                "estimator_to_controller",
                "controller_to_scheduler",
                "controller_solve",
                "end_to_end",
            ]),
            vlines: vec![],
            hlines: hlines.clone(),
        };
        let jitter = LogLogChart {
            title: "tick release jitter (lateness of each release after its scheduled instant) and overrun of late commands"
                .into(),
            x_label,
            y_label: "jitter, overrun [µs]".into(),
            series: series(&["release_jitter", "overrun"]),
            vlines: vec![],
            hlines,
        };
        if self.paced && !jitter.series.is_empty() {
            LogLogChart::write_stacked(
                &[(&hops, LegendCorner::UpperLeft), (&jitter, LegendCorner::UpperLeft)],
                out,
                "latency.svg",
            )
        } else {
            LogLogChart::write_stacked(&[(&hops, LegendCorner::UpperLeft)], out, "latency.svg")
        }
    }
}
