//! Process supervision for the iceoryx2 transport: spawning the estimator
//! and controller as child processes of the same binary, the readiness
//! handshake, liveness checks, shutdown, removal of every shared-memory
//! file of the run's prefix, and the sweep of dead runs' leftovers.

mod affinity;
mod child;
mod child_set;
mod cleanup;
mod emergency;
mod external;
mod external_env;
mod external_hello;
pub mod realtime;
mod signals;
mod spawn;
mod stale;

pub use affinity::{allowed_cpus, online_cpus, pin_current_thread, placement};
pub use child::{run_child, ChildError, ChildOptions, Role};
pub use child_set::ChildSet;
pub use cleanup::{emptied_node_dirs, prefix_files, remove_prefix_files, unique_prefix, PrefixGuard};
pub use emergency::emergency_cleanup;
pub use external::{announce, await_external, ExternalNode, ExternalOptions, ExternalWatch, Handshake, DEFAULT_CONNECT_TIMEOUT};
pub use external_env::{env_file_paths, write_env_files, StartupData, ENV_PREFIX};
pub use external_hello::{check_hello, send_hello, HandshakeError, RoleContract};
pub use signals::{watch_signals, StopSignals};
pub use spawn::{ChildEnd, ChildNode, READY_TIMEOUT, SHUTDOWN_GRACE};
pub use stale::{parse_prefix, pid_alive, remove_stale, stale_prefixes, sweep_stale, StalePrefix};
