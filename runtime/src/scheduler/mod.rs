//! The scheduler owns the simulation clock and drives the plant. In
//! **lockstep** mode it waits for `Command{k}` before integrating, so results
//! never depend on wall-clock timing. In **paced** mode ticks are released at
//! absolute wall-clock instants; a command that misses its deadline is
//! counted and the plant holds the last applied command — what was applied
//! is recorded either way.

mod allocate;
mod clock;
mod drive;
mod inproc;
mod ipc;
mod misses;
mod numeric;
mod pending;
mod receive;

pub use allocate::BodyTorqueAllocation;
pub use clock::{bare_release_jitter_ns, sleep_until_mono_ns, STOP_CHECK};
pub use drive::{drive, DriveOptions, DriveOutcome, Mode, Ports, TickRecord, TickTiming};
pub use inproc::{run_inproc, with_inproc_nodes};
pub use ipc::{run_ipc, with_ipc_nodes, IpcOptions, Pids};
pub use pending::MAX_PENDING_TICKS;
pub use receive::{receive_for, Watch, RECEIVE_SLICE};

/// How the nodes are connected.
#[derive(Debug, Clone)]
pub enum Transport {
    /// Threads and in-process channels in one process.
    Inproc,
    /// Separate processes over iceoryx2 shared memory.
    Ipc(IpcOptions),
}

impl Transport {
    /// The name written to summary.json: the CLI's own (`--transport`).
    pub fn name(&self) -> &'static str {
        match self {
            Transport::Inproc => "inproc",
            Transport::Ipc(_) => "ipc",
        }
    }

    /// Where the nodes run, as summary.json's `placement` says it.
    pub fn placement(&self) -> String {
        match self {
            Transport::Inproc => "in-process threads, unpinned".to_string(),
            Transport::Ipc(o) => crate::process::placement(o.pin),
        }
    }
}

pub use crate::run_error::{NodeOutput, RunError};
