//! The closed loop's rate and the paced scheduler's release jitter: a short
//! `finepoint bench loop` (paper-demo, 200 ticks, 4 ms paced period), first
//! as the process starts, then with `--realtime` (1 ns timer slack,
//! SCHED_FIFO, mlockall where permitted; what was got is printed). Quote
//! the ratios scheduler / bare loop: the bare `clock_nanosleep` loop is
//! measured in the same run with the same period and count, and absolute
//! times on 2 shared cores are noise.
//!
//! `cargo bench --bench loop`

use finepoint_runtime::commands::bench_loop::{measure, table, BenchLoopRequest, PacedTransport};
use finepoint_runtime::scheduler::IpcOptions;
use finepoint_runtime::transport::ipc::WaitStrategy;

fn main() {
    let ipc = IpcOptions {
        exe: env!("CARGO_BIN_EXE_finepoint").into(),
        wait: WaitStrategy::Block,
        stop: None,
        prefix: None,
        pin: None,
        external: Default::default(),
    };
    // Without --realtime first: --realtime changes this process for good.
    for realtime in [false, true] {
        let request = BenchLoopRequest {
            scenario: concat!(env!("CARGO_MANIFEST_DIR"), "/configs/paper-demo.toml").into(),
            overrides: Vec::new(),
            ticks: 200,
            periods_ms: vec![4.0],
            paced_transport: PacedTransport::Ipc,
            realtime,
            json: false,
            out: None,
            ipc: ipc.clone(),
            stop: None,
        };
        match measure(&request) {
            Ok(report) => print!("{}", table(&report)),
            Err(e) => {
                eprintln!("bench loop failed: {e}");
                std::process::exit(1);
            }
        }
        println!();
    }
}
