//! `--realtime`: what a process asks of the kernel for a tight loop, and
//! what it was granted, read back rather than assumed.
//!
//! * a 1 ns timer slack (`prctl(PR_SET_TIMERSLACK)`; the default 50 µs lets
//!   the kernel coalesce an absolute `clock_nanosleep` wake-up that late),
//! * `SCHED_FIFO` at [`FIFO_PRIORITY`] for the scheduler and
//!   [`NODE_FIFO_PRIORITY`] for a node process (`sched_setscheduler` on the
//!   calling thread; threads it creates afterwards inherit it, so the
//!   in-process nodes run at the scheduler's),
//! * `mlockall(MCL_CURRENT | MCL_FUTURE)` (no page fault in the loop).
//!
//! Each is attempted where permitted and never fails a run: a refusal is
//! reported with its errno. The scheduler applies it to itself; each node
//! process started by [`crate::process::ChildNode::spawn`] is passed
//! `--realtime`, applies it to itself and reports what it got on a
//! `realtime {json}` line before its `ready` line (an internal line between
//! finepoint processes; the iceoryx2 wire contract is unchanged).
//!
//! ```no_run
//! let got = finepoint_runtime::process::realtime::apply(true);
//! println!("timer slack {} ns, SCHED_FIFO {:?}", got.timer_slack_ns, got.sched_fifo.status);
//! ```
//!
//! (Slightly above 300 lines on purpose: each request sits beside the
//! read-back that checks it, so what is claimed and what is verified cannot
//! drift apart.)

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// The SCHED_FIFO priority the scheduler asks for: moderate (1–99), below
/// the kernel's own threaded interrupt handlers (50) so a stuck loop cannot
/// starve them.
pub const FIFO_PRIORITY: i32 = 40;

/// The SCHED_FIFO priority a node process asks for: one below the
/// scheduler's, so that a node still computing a late answer never holds
/// off the scheduler's next release. (In-process node threads inherit the
/// scheduler's own priority.)
pub const NODE_FIFO_PRIORITY: i32 = FIFO_PRIORITY - 1;

/// The timer slack asked for, ns.
pub const TIMER_SLACK_NS: u64 = 1;

/// CAP_IPC_LOCK's bit in the capability sets of /proc/self/status.
const CAP_IPC_LOCK: u32 = 14;

/// Whether this process applied `--realtime` (its children are then passed it).
static REQUESTED: AtomicBool = AtomicBool::new(false);

/// What the node processes reported, by pid, until the run takes it.
static NODE_REPORTS: Mutex<Vec<(u32, ProcessRealtime)>> = Mutex::new(Vec::new());

/// The outcome of one setting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GrantStatus {
    /// Granted (and read back).
    Got,
    /// Asked for and refused; `error` says why.
    Refused,
    /// Not asked for (no `--realtime`).
    NotRequested,
}

/// One setting: granted, refused (with the errno text) or not asked for.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Grant {
    /// The outcome.
    pub status: GrantStatus,
    /// Why it was refused, e.g. "EPERM: Operation not permitted (os error 1)".
    pub error: Option<String>,
}

impl Grant {
    fn got() -> Self {
        Self { status: GrantStatus::Got, error: None }
    }
    fn refused(error: String) -> Self {
        Self { status: GrantStatus::Refused, error: Some(error) }
    }
    fn not_requested() -> Self {
        Self { status: GrantStatus::NotRequested, error: None }
    }
    /// "got", "refused (why)" or "not requested".
    pub fn text(&self) -> String {
        match (self.status, &self.error) {
            (GrantStatus::Got, _) => "got".into(),
            (GrantStatus::Refused, Some(e)) => format!("refused ({e})"),
            (GrantStatus::Refused, None) => "refused".into(),
            (GrantStatus::NotRequested, _) => "not requested".into(),
        }
    }
}

/// What one process has: read back from the kernel after asking.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ProcessRealtime {
    /// The calling thread's timer slack as read back (`PR_GET_TIMERSLACK`), ns.
    pub timer_slack_ns: u64,
    /// SCHED_FIFO for the calling thread (read back with `sched_getscheduler`).
    pub sched_fifo: Grant,
    /// The SCHED_FIFO priority when granted.
    pub fifo_priority: Option<i32>,
    /// mlockall(MCL_CURRENT | MCL_FUTURE) (read back as a non-zero VmLck).
    pub mlockall: Grant,
}

impl ProcessRealtime {
    /// One line: "timer slack 1 ns, SCHED_FIFO got (priority 40), mlockall got".
    pub fn text(&self) -> String {
        let prio = self.fifo_priority.map(|p| format!(" (priority {p})")).unwrap_or_default();
        format!(
            "timer slack {} ns, SCHED_FIFO {}{prio}, mlockall {}",
            self.timer_slack_ns,
            self.sched_fifo.text(),
            self.mlockall.text()
        )
    }
}

/// summary.json → `realtime`: what was asked, what the scheduler process
/// got, and what each node process reported.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct RealtimeSummary {
    /// Whether `--realtime` was given.
    pub requested: bool,
    /// The scheduler process.
    #[serde(flatten)]
    pub scheduler: ProcessRealtime,
    /// Node processes (iceoryx2), by name; empty in-process, where the
    /// node threads inherit the scheduler's settings.
    pub nodes: BTreeMap<String, ProcessRealtime>,
}

impl Default for RealtimeSummary {
    fn default() -> Self {
        Self { requested: false, scheduler: current(), nodes: BTreeMap::new() }
    }
}

fn errno_text(e: &std::io::Error) -> String {
    let name = match e.raw_os_error() {
        Some(libc::EPERM) => "EPERM: ",
        Some(libc::ENOMEM) => "ENOMEM: ",
        Some(libc::EINVAL) => "EINVAL: ",
        Some(libc::EAGAIN) => "EAGAIN: ",
        Some(libc::ESRCH) => "ESRCH: ",
        _ => "",
    };
    format!("{name}{e}")
}

/// The calling thread's timer slack, ns.
fn timer_slack_ns() -> u64 {
    // SAFETY: PR_GET_TIMERSLACK takes no pointer; it returns the slack.
    let r = unsafe { libc::prctl(libc::PR_GET_TIMERSLACK, 0, 0, 0, 0) };
    r.max(0) as u64
}

/// Whether the calling thread runs under SCHED_FIFO.
fn is_fifo() -> bool {
    // SAFETY: sched_getscheduler(0) only reads the calling thread's policy.
    unsafe { libc::sched_getscheduler(0) == libc::SCHED_FIFO }
}

/// A field of /proc/self/status (the text after "Name:").
fn status_field(name: &str) -> Option<String> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    text.lines().find_map(|l| l.strip_prefix(name).map(|v| v.trim().to_string()))
}

/// Locked memory, kB (VmLck).
fn locked_kb() -> u64 {
    status_field("VmLck:").and_then(|v| v.trim_end_matches("kB").trim().parse().ok()).unwrap_or(0)
}

/// Why mlockall(MCL_FUTURE) must not be asked for: without CAP_IPC_LOCK a
/// finite RLIMIT_MEMLOCK would make later allocations fail once it is used up.
fn memlock_limit_refusal() -> Option<String> {
    let cap = status_field("CapEff:").and_then(|v| u64::from_str_radix(&v, 16).ok()).unwrap_or(0);
    if cap & (1 << CAP_IPC_LOCK) != 0 {
        return None;
    }
    let mut lim = libc::rlimit { rlim_cur: 0, rlim_max: 0 };
    // SAFETY: getrlimit writes into `lim` only.
    if unsafe { libc::getrlimit(libc::RLIMIT_MEMLOCK, &mut lim) } != 0 || lim.rlim_cur == libc::RLIM_INFINITY {
        return None;
    }
    Some(format!(
        "not attempted: no CAP_IPC_LOCK and RLIMIT_MEMLOCK is {} KiB, so locking future mappings could make later allocations fail (raise `ulimit -l` to unlimited)",
        lim.rlim_cur / 1024
    ))
}

/// What this process has now, asking for nothing.
pub fn current() -> ProcessRealtime {
    ProcessRealtime {
        timer_slack_ns: timer_slack_ns(),
        sched_fifo: Grant::not_requested(),
        fifo_priority: None,
        mlockall: Grant::not_requested(),
    }
}

/// With `requested`, ask for the 1 ns timer slack, SCHED_FIFO and mlockall
/// for this process (the calling thread's slack and policy: call it on the
/// thread that runs the loop, before it starts any other) and remember it,
/// so node processes spawned later are passed `--realtime`. Without, only
/// read the timer slack. Never fails: refusals are in the result.
pub fn apply(requested: bool) -> ProcessRealtime {
    apply_at(requested, FIFO_PRIORITY)
}

/// As [`apply`], asking for SCHED_FIFO at `priority` (a node process:
/// [`NODE_FIFO_PRIORITY`]).
pub fn apply_at(requested: bool, priority: i32) -> ProcessRealtime {
    if !requested {
        return current();
    }
    REQUESTED.store(true, Ordering::SeqCst);
    // SAFETY: PR_SET_TIMERSLACK takes the slack by value; no pointer.
    unsafe { libc::prctl(libc::PR_SET_TIMERSLACK, TIMER_SLACK_NS as libc::c_ulong, 0, 0, 0) };
    let param = libc::sched_param { sched_priority: priority };
    // SAFETY: sched_setscheduler(0, …) reads `param` and changes only the calling thread.
    let fifo_rc = unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) };
    let fifo_err = std::io::Error::last_os_error();
    let sched_fifo = match (fifo_rc, is_fifo()) {
        (0, true) => Grant::got(),
        (0, false) => Grant::refused("sched_setscheduler returned 0 but the policy reads back as not SCHED_FIFO".into()),
        _ => Grant::refused(errno_text(&fifo_err)),
    };
    let mlockall = match memlock_limit_refusal() {
        Some(why) => Grant::refused(why),
        None => {
            // SAFETY: mlockall takes flags only.
            match unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } {
                0 if locked_kb() > 0 => Grant::got(),
                0 => Grant::refused("mlockall returned 0 but VmLck reads 0 kB".into()),
                _ => Grant::refused(errno_text(&std::io::Error::last_os_error())),
            }
        }
    };
    let fifo_priority = (sched_fifo.status == GrantStatus::Got).then_some(priority);
    ProcessRealtime { timer_slack_ns: timer_slack_ns(), sched_fifo, fifo_priority, mlockall }
}

/// Whether [`apply`] was called with `requested` in this process.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}

/// The line a node process prints before `ready` (see the module doc).
pub fn report_line(got: &ProcessRealtime) -> String {
    format!("realtime {}", serde_json::to_string(got).unwrap_or_else(|_| "{}".into()))
}

/// Parse a node's [`report_line`]; None if the line is not one.
pub fn parse_report_line(line: &str) -> Option<ProcessRealtime> {
    serde_json::from_str(line.trim().strip_prefix("realtime ")?).ok()
}

/// Keep what the node process `pid` reported, until [`take_node_report`].
pub fn record_node_report(pid: u32, got: ProcessRealtime) {
    if let Ok(mut v) = NODE_REPORTS.lock() {
        v.retain(|(p, _)| *p != pid);
        v.push((pid, got));
    }
}

/// What the node process `pid` reported (removed from the keeping).
pub fn take_node_report(pid: u32) -> Option<ProcessRealtime> {
    let mut v = NODE_REPORTS.lock().ok()?;
    let i = v.iter().position(|(p, _)| *p == pid)?;
    Some(v.swap_remove(i).1)
}

/// The summary of a run: the scheduler's `got`, and the reports of the
/// node processes `nodes` (name, pid) that sent one.
pub fn summary(requested: bool, got: ProcessRealtime, nodes: &[(&str, u32)]) -> RealtimeSummary {
    let nodes = nodes.iter().filter_map(|(n, pid)| Some((n.to_string(), take_node_report(*pid)?))).collect();
    RealtimeSummary { requested, scheduler: got, nodes }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_line_round_trips_and_other_lines_are_not_reports() {
        let got = ProcessRealtime {
            timer_slack_ns: 1,
            sched_fifo: Grant::refused("EPERM: Operation not permitted (os error 1)".into()),
            fifo_priority: None,
            mlockall: Grant::got(),
        };
        assert_eq!(parse_report_line(&report_line(&got)), Some(got));
        assert_eq!(parse_report_line("ready"), None);
    }

    #[test]
    fn without_a_request_nothing_is_asked_for() {
        let got = apply(false);
        assert_eq!(got.sched_fifo.status, GrantStatus::NotRequested);
        assert_eq!(got.mlockall.status, GrantStatus::NotRequested);
        assert_eq!(got.timer_slack_ns, timer_slack_ns());
    }
}
