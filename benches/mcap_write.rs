//! What writing MCAP costs per tick while a run goes, beside the plain log:
//! paper-demo (600 ticks, in-process, lockstep) run 5 times with both a
//! `--record` log writer and a `--mcap` writer in its tick sink; each
//! writer's call is timed per tick (the order alternates tick by tick), and
//! each `finish` once. Quote the ratio MCAP / log of the medians and of the
//! means measured here side by side: the mean carries the chunks' LZ4
//! compression (one per 1 MiB of JSON), the median the per-message work.
//!
//! `cargo bench --bench mcap_write`

use finepoint_runtime::commands::run::{create_log, create_mcap, execute_with, Transport};
use finepoint_runtime::record::LogEnd;
use finepoint_runtime::scenario::load_scenario;
use finepoint_runtime::scheduler::Mode;
use hdrhistogram::Histogram;
use std::time::Instant;

const RUNS: usize = 5;

fn ns(t: Instant) -> u64 {
    t.elapsed().as_nanos() as u64
}

fn main() {
    let scn = load_scenario(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/paper-demo.toml").as_ref()).expect("paper-demo loads");
    let dir = tempfile::tempdir().expect("a temporary folder");
    let mut hist = [(); 3].map(|_| Histogram::<u64>::new_with_bounds(1, 60_000_000_000, 3).expect("1 ns to 60 s, 3 figures"));
    let (mut sums, mut finish_ns, mut bytes) = ([0u64; 2], [0u64; 2], [0u64; 2]);
    let mut ticks = 0u64;
    for run in 0..RUNS {
        let (log_path, mcap_path) = (dir.path().join(format!("{run}.fplog")), dir.path().join(format!("{run}.mcap")));
        let mut log = create_log(&log_path, &scn, "inproc", Mode::Lockstep).expect("log");
        let mut mcap = create_mcap(&mcap_path, &scn, "inproc", Mode::Lockstep).expect("mcap");
        let mut last = None::<Instant>;
        execute_with(&scn, &Transport::Inproc, Mode::Lockstep, &mut |r, m| {
            if let Some(t) = last {
                hist[2].saturating_record(ns(t).max(1));
            }
            let mut time_log = || {
                let t = Instant::now();
                log.write_tick(r).expect("log write");
                ns(t)
            };
            let (log_ns, mcap_ns);
            if r.sample.tick % 2 == 0 {
                log_ns = time_log();
                let t = Instant::now();
                mcap.write_tick(r, m).expect("mcap write");
                mcap_ns = ns(t);
            } else {
                let t = Instant::now();
                mcap.write_tick(r, m).expect("mcap write");
                mcap_ns = ns(t);
                log_ns = time_log();
            }
            for (i, v) in [log_ns, mcap_ns].into_iter().enumerate() {
                hist[i].saturating_record(v.max(1));
                sums[i] += v;
            }
            ticks += 1;
            last = Some(Instant::now());
            Ok(())
        })
        .expect("paper-demo runs");
        let t = Instant::now();
        log.finish(LogEnd::Completed).expect("log finish");
        finish_ns[0] += ns(t);
        let t = Instant::now();
        mcap.finish().expect("mcap finish");
        finish_ns[1] += ns(t);
        bytes[0] += std::fs::metadata(&log_path).map_or(0, |m| m.len());
        bytes[1] += std::fs::metadata(&mcap_path).map_or(0, |m| m.len());
    }
    println!("paper-demo, inproc lockstep, {RUNS} runs, {ticks} ticks; per tick, µs");
    println!("{:<22} {:>8} {:>8} {:>8} {:>10} {:>10}", "writer", "p50", "p99", "mean", "finish", "bytes/tick");
    for (i, name) in ["plain log (--record)", "MCAP (--mcap)"].into_iter().enumerate() {
        let h = &hist[i];
        println!(
            "{name:<22} {:>8.2} {:>8.2} {:>8.2} {:>10.1} {:>10.0}",
            h.value_at_quantile(0.5) as f64 / 1e3,
            h.value_at_quantile(0.99) as f64 / 1e3,
            sums[i] as f64 / ticks as f64 / 1e3,
            finish_ns[i] as f64 / RUNS as f64 / 1e3,
            bytes[i] as f64 / ticks as f64
        );
    }
    let p50 = |i: usize| hist[i].value_at_quantile(0.5) as f64;
    println!("ratio MCAP / log: median {:.1}x, mean {:.1}x", p50(1) / p50(0), sums[1] as f64 / sums[0] as f64);
    println!("the rest of the tick (sink to sink, the run's own work): median {:.1} µs", p50(2) / 1e3);
}
