//! `finepoint bench ipc`: what finepoint's transport costs beside raw
//! iceoryx2, measured in the same run. Three ping-pongs with the tick's
//! payloads (a SensorSample out, a Command back): (a) the baseline written
//! directly against iceoryx2 0.10, pong in another process
//! ([`raw`]); (b) the same through finepoint's transport, message types,
//! receive loop and node loop, pong in another process ([`pingpong`]);
//! (c) the in-process transport, pong on a thread. They run interleaved in
//! [`ROUNDS`] rounds, so a noisy neighbour hits all three alike; each
//! round's median ratio is printed beside the pooled one. Then a real
//! lockstep run over iceoryx2 gives the loop's overhead per tick: the
//! end-to-end latency (release to command received) minus the estimator's
//! and the controller's compute.
//!
//! Ping and pong are pinned to two CPUs when the machine has two (the
//! placement is reported); every pong is reaped and the run's prefix
//! removed on every path, including errors and SIGINT.
//!
//! (Slightly above 300 lines on purpose: the three measurements and the
//! loop overhead are interleaved round by round in one function, so that a
//! noisy neighbour hits them alike; the ping-pongs themselves live in
//! [`raw`] and [`pingpong`].)

mod pingpong;
mod raw;

pub use pingpong::{serve_pong, PongError};

use super::CommandError;
use crate::process::{pin_current_thread, unique_prefix, ChildNode, ChildSet, PrefixGuard, SHUTDOWN_GRACE};
use crate::scenario::load_scenario;
use crate::scheduler::{run_ipc, IpcOptions, Mode, RunError, TickRecord, Watch};
use crate::transport::ipc::{channel, IpcNode, WaitStrategy};
use crate::transport::{inproc, Publisher};
use finepoint_msgs::{Command, SensorSample};
use hdrhistogram::Histogram;
use serde::Serialize;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

/// The pong's name in messages and in `finepoint node`.
pub const PONG: &str = "bench-pong";
/// The longest single wait before the stop flag and the pong are looked at.
pub const POLL_SLICE: Duration = Duration::from_millis(100);
/// Rounds the samples are split into, each running (a), (b), (c) in turn.
pub const ROUNDS: usize = 5;
/// Round trips of each kind before the first measured one.
pub const WARMUP: usize = 1000;
/// Ticks of the lockstep run left out of the loop overhead.
const LOOP_WARMUP_TICKS: u64 = 20;
/// A pong silent this long fails the bench.
const PONG_TIMEOUT: Duration = Duration::from_secs(10);

/// What `bench ipc` was asked.
#[derive(Debug, Clone)]
pub struct BenchIpcRequest {
    /// Measured round trips of each kind.
    pub samples: usize,
    /// The finepoint binary the pongs and nodes are started from.
    pub exe: PathBuf,
    /// Scenario of the lockstep run that gives the loop overhead.
    pub scenario: PathBuf,
    /// Ticks of that run at most.
    pub loop_ticks: u64,
    /// CPUs for ping and pong (None: CPUs 0 and 1 if there are two, else unpinned).
    pub cpus: Option<[usize; 2]>,
    /// Print JSON instead of the table.
    pub json: bool,
    /// Set by SIGINT/SIGTERM.
    pub stop: Option<Arc<AtomicBool>>,
}

/// Round-trip percentiles, ns.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct RoundTripNs {
    /// Median.
    pub p50_ns: u64,
    /// 99th percentile.
    pub p99_ns: u64,
    /// 99.9th percentile.
    pub p999_ns: u64,
    /// Maximum.
    pub max_ns: u64,
}

/// Loop overhead per tick, ns.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct OverheadNs {
    /// Median.
    pub p50: u64,
    /// 99th percentile.
    pub p99: u64,
}

/// The report (`--json` prints exactly this).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BenchIpcReport {
    /// Bytes of the ping (a SensorSample; the pong is a Command).
    pub payload_bytes: usize,
    /// Where ping and pong ran.
    pub placement: String,
    /// (a) raw iceoryx2.
    pub raw: RoundTripNs,
    /// (b) finepoint's iceoryx2 transport.
    pub finepoint: RoundTripNs,
    /// (c) finepoint's in-process transport.
    pub inproc: RoundTripNs,
    /// finepoint p50 / raw p50.
    pub ratio_to_raw: f64,
    /// End-to-end minus component compute per tick of a lockstep iceoryx2 run.
    pub loop_overhead_ns: OverheadNs,
}

/// Round-trip times, ns.
pub struct RoundTrips(Histogram<u64>);

impl RoundTrips {
    fn new() -> Self {
        Self(Histogram::new_with_bounds(1, 3_600_000_000_000, 3).expect("bounds are valid"))
    }

    /// Add one round trip.
    pub fn record(&mut self, ns: u64) {
        self.0.saturating_record(ns.max(1));
    }

    fn add(&mut self, other: &RoundTrips) {
        self.0.add(&other.0).expect("same bounds");
    }

    fn percentiles(&self) -> RoundTripNs {
        let q = |q| self.0.value_at_quantile(q);
        RoundTripNs { p50_ns: q(0.5), p99_ns: q(0.99), p999_ns: q(0.999), max_ns: self.0.max() }
    }
}

/// The three ping-pongs' round trips, pooled, and each round's p50 ratio.
struct PingPongs {
    raw: RoundTrips,
    finepoint: RoundTrips,
    inproc: RoundTrips,
    round_ratios: Vec<f64>,
}

/// Run (a), (b) and (c) interleaved, ping on `cpus[0]`, pongs on `cpus[1]`.
fn ping_pongs(req: &BenchIpcRequest, cpus: Option<[usize; 2]>) -> Result<PingPongs, RunError> {
    if let Some([ping, _]) = cpus {
        pin_current_thread(ping).map_err(RunError::Build)?;
    }
    let stop = req.stop.as_deref();
    let guard = PrefixGuard::new(unique_prefix());
    let prefix = guard.prefix().to_string();
    let mut raw_ping = raw::RawPinger::new(&prefix)?;
    let node = IpcNode::new(&prefix, "bench_ping")?;
    let mut sensors = node.publisher::<SensorSample>(channel::SENSORS)?;
    let mut commands = node.subscriber::<Command>(channel::COMMAND, WaitStrategy::Block)?;
    let extra: Vec<String> = cpus.map(|[_, pong]| vec!["--cpu".to_string(), pong.to_string()]).unwrap_or_default();
    // Dropped on every early return: a ChildSet kills and reaps what still runs.
    let mut children = ChildSet::default();
    for kind in [pingpong::KIND_RAW, pingpong::KIND_FINEPOINT] {
        children.nodes.push(ChildNode::spawn(&req.exe, PONG, &prefix, &extra, kind, stop)?);
    }
    let (mut in_tx, mut in_rx) = inproc::channel::<SensorSample>("sensors");
    let (mut out_tx, mut out_rx) = inproc::channel::<Command>("command");
    let result = std::thread::scope(|s| {
        let pong = s.spawn(move || {
            if let Some([_, c]) = cpus {
                pin_current_thread(c).map_err(RunError::Build)?;
            }
            let watch = crate::nodes::NodeWatch::idle(Duration::from_secs(60));
            crate::nodes::run_node(PONG, &mut in_rx, std::slice::from_mut(&mut out_tx), &watch, pingpong::answer)
                .map_err(|e| RunError::Spawn { node: PONG, message: e.to_string() })
        });
        let mut alive = || children.check_alive();
        let mut watch = Watch { liveness: &mut alive, stop, peer_timeout: PONG_TIMEOUT };
        let mut out =
            PingPongs { raw: RoundTrips::new(), finepoint: RoundTrips::new(), inproc: RoundTrips::new(), round_ratios: vec![] };
        let (mut fp_tick, mut in_tick) = (0, 0);
        let measured = (|| {
            raw_ping.round_trips(WARMUP, None, &mut watch)?;
            pingpong::round_trips(&mut sensors, &mut commands, &mut fp_tick, WARMUP, None, &mut watch)?;
            pingpong::round_trips(&mut in_tx, &mut out_rx, &mut in_tick, WARMUP, None, &mut watch)?;
            for round in 0..ROUNDS {
                let n = req.samples / ROUNDS + usize::from(round < req.samples % ROUNDS);
                let (mut r, mut f, mut i) = (RoundTrips::new(), RoundTrips::new(), RoundTrips::new());
                raw_ping.round_trips(n, Some(&mut r), &mut watch)?;
                pingpong::round_trips(&mut sensors, &mut commands, &mut fp_tick, n, Some(&mut f), &mut watch)?;
                pingpong::round_trips(&mut in_tx, &mut out_rx, &mut in_tick, n, Some(&mut i), &mut watch)?;
                out.round_ratios.push(f.percentiles().p50_ns as f64 / r.percentiles().p50_ns as f64);
                out.raw.add(&r);
                out.finepoint.add(&f);
                out.inproc.add(&i);
            }
            Ok::<_, RunError>(())
        })();
        // Stop every pong whatever happened; a failed stop only means it is gone already.
        let _ = in_tx.publish(&<SensorSample as crate::nodes::Ticked>::stop());
        drop(in_tx);
        let _ = raw_ping.stop();
        let _ = sensors.publish(&<SensorSample as crate::nodes::Ticked>::stop());
        let thread = pong.join().unwrap_or_else(|_| Err(RunError::Spawn { node: PONG, message: "the thread panicked".into() }));
        measured.and(thread.map(|_| ())).map(|_| out)
    });
    children.shutdown(SHUTDOWN_GRACE);
    drop((raw_ping, sensors, commands, node));
    drop(guard);
    result
}

/// Loop overhead per tick of a lockstep iceoryx2 run of `req.scenario`.
fn loop_overhead(req: &BenchIpcRequest) -> Result<(OverheadNs, u64), CommandError> {
    let mut scn = load_scenario(&req.scenario)?;
    scn.clock.duration_s = scn.clock.duration_s.min(req.loop_ticks as f64 * scn.clock.period_s);
    let opts = IpcOptions {
        exe: req.exe.clone(),
        wait: WaitStrategy::Block,
        stop: req.stop.clone(),
        prefix: None,
        pin: None,
        external: Default::default(),
    };
    let mut h = RoundTrips::new();
    let mut on_tick = |r: &TickRecord| {
        let t = &r.timing;
        let compute = r.estimate.compute_ns + r.command.compute_ns;
        if r.sample.tick >= LOOP_WARMUP_TICKS && !t.missed && t.command_received_mono_ns > t.release_mono_ns {
            h.record((t.command_received_mono_ns - t.release_mono_ns).saturating_sub(compute));
        }
        Ok(())
    };
    let (outcome, _) = run_ipc(&scn, Mode::Lockstep, &opts, &mut on_tick)?;
    if let Some(e) = outcome.failure {
        return Err(e.into());
    }
    let p = h.percentiles();
    Ok((OverheadNs { p50: p.p50_ns, p99: h.0.value_at_quantile(0.99) }, h.0.len()))
}

/// Run the bench and print its table (or JSON).
pub fn run(req: &BenchIpcRequest) -> Result<BenchIpcReport, CommandError> {
    if req.samples < ROUNDS {
        return Err(CommandError::Usage(format!("`--samples` = {} is too few: at least {ROUNDS} (one per round)", req.samples)));
    }
    let allowed = crate::process::allowed_cpus();
    let cpus = match req.cpus {
        Some(c) => match c.iter().find(|c| !allowed.contains(c)) {
            Some(bad) => {
                return Err(CommandError::Usage(format!(
                    "`--cpus` names CPU {bad}, but this process may run on CPUs {allowed:?} only (its affinity mask)"
                )))
            }
            None => Some(c),
        },
        None if allowed.len() >= 2 => Some([allowed[0], allowed[1]]),
        None => None,
    };
    let placement = match cpus {
        Some([a, b]) => format!("ping on CPU {a}, pong on CPU {b} (pinned; the loop run unpinned)"),
        None => "unpinned (one CPU allowed)".to_string(),
    };
    let pp = std::thread::scope(|s| s.spawn(|| ping_pongs(req, cpus)).join())
        .unwrap_or_else(|_| Err(RunError::Spawn { node: PONG, message: "the ping thread panicked".into() }))?;
    let (loop_overhead_ns, loop_ticks) = loop_overhead(req)?;
    let (raw, finepoint) = (pp.raw.percentiles(), pp.finepoint.percentiles());
    let report = BenchIpcReport {
        payload_bytes: size_of::<SensorSample>(),
        placement,
        raw,
        finepoint,
        inproc: pp.inproc.percentiles(),
        ratio_to_raw: finepoint.p50_ns as f64 / raw.p50_ns as f64,
        loop_overhead_ns,
    };
    if req.json {
        println!("{}", serde_json::to_string_pretty(&report).expect("the report serialises"));
    } else {
        print_table(&report, req, &pp.round_ratios, loop_ticks);
    }
    Ok(report)
}

fn print_table(r: &BenchIpcReport, req: &BenchIpcRequest, rounds: &[f64], loop_ticks: u64) {
    let us = |ns: u64| ns as f64 / 1e3;
    println!(
        "bench ipc: {} round trips of each kind in {ROUNDS} interleaved rounds (after {WARMUP} warm-up); ping {} B (SensorSample), pong {} B (Command)",
        req.samples,
        r.payload_bytes,
        size_of::<Command>()
    );
    println!("placement: {}", r.placement);
    println!("{:<34} {:>9} {:>9} {:>9} {:>9}", "round trip [µs]", "p50", "p99", "p99.9", "max");
    for (name, p) in [
        ("(a) raw iceoryx2, 2 processes", r.raw),
        ("(b) finepoint ipc, 2 processes", r.finepoint),
        ("(c) finepoint inproc, 2 threads", r.inproc),
    ] {
        println!("{name:<34} {:>9.1} {:>9.1} {:>9.1} {:>9.1}", us(p.p50_ns), us(p.p99_ns), us(p.p999_ns), us(p.max_ns));
    }
    let per_round: Vec<String> = rounds.iter().map(|x| format!("{x:.2}")).collect();
    let mut sorted = rounds.to_vec();
    sorted.sort_by(f64::total_cmp);
    println!(
        "ratio_to_raw (b p50 / a p50): {:.2} (per round: {}; median {:.2}); target ≤ 1.5: {}",
        r.ratio_to_raw,
        per_round.join(", "),
        sorted[sorted.len() / 2],
        if r.ratio_to_raw <= 1.5 { "met" } else { "NOT met" }
    );
    println!(
        "loop overhead per tick (lockstep ipc run of {}, {loop_ticks} ticks: end-to-end − estimator − controller compute): p50 {:.1} µs, p99 {:.1} µs",
        req.scenario.display(),
        us(r.loop_overhead_ns.p50),
        us(r.loop_overhead_ns.p99)
    );
}
