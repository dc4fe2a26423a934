//! Process supervision for the iceoryx2 transport: spawning the estimator
//! and controller as child processes of the same binary, the readiness
//! handshake, liveness checks, shutdown, and removal of every shared-memory
//! file of the run's prefix.

mod affinity;
mod child;
mod cleanup;
mod spawn;

pub use affinity::{online_cpus, pin_current_thread, placement};
pub use child::{run_child, ChildError, Role};
pub use cleanup::{prefix_files, remove_prefix_files, unique_prefix, PrefixGuard};
pub use spawn::{ChildNode, ChildSet};
