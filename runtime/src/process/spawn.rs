//! Spawning the node processes, watching them, and stopping them all at once.

use super::emergency::{register_child, unregister_child};
use crate::run_error::{NodeOutput, RunError};
use std::io::{BufRead, BufReader, Read, Write};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::{Duration, Instant};

/// How long a child may take to say it is ready.
pub const READY_TIMEOUT: Duration = Duration::from_secs(20);

/// How long each shutdown step (stop message, SIGTERM) is given before the next.
pub const SHUTDOWN_GRACE: Duration = Duration::from_millis(500);

/// The longest wait without looking at the stop flag.
const SLICE: Duration = Duration::from_millis(50);

/// How long a dead child's last messages are waited for before its death
/// is reported (its stderr pipe closes when it exits).
const LAST_WORDS: Duration = Duration::from_millis(500);

/// How a child process ended, as its supervisor saw it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ChildEnd {
    /// Exited with status 0, which a node does only after it has received
    /// and forwarded the stop message.
    OnTheStop,
    /// Exited otherwise before it was signalled (a crash, a kill, an error): its status.
    Died(String),
    /// Exited after the supervisor's SIGTERM: its status.
    AfterSigterm(String),
    /// SIGKILLed by the supervisor.
    Killed,
}

impl std::fmt::Display for ChildEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ChildEnd::OnTheStop => write!(f, "ended on the stop message"),
            ChildEnd::Died(status) => write!(f, "died ({status})"),
            ChildEnd::AfterSigterm(status) => write!(f, "ignored the stop message and ended after SIGTERM ({status})"),
            ChildEnd::Killed => write!(f, "ignored the stop message and SIGTERM and was SIGKILLed"),
        }
    }
}

/// One node process.
pub struct ChildNode {
    /// Which node.
    pub name: &'static str,
    child: Child,
    reaped: bool,
    /// The last signal this supervisor sent it.
    signalled: Option<libc::c_int>,
    /// How it ended, once reaped.
    end: Option<ChildEnd>,
    /// Set when the child has written anything to its stderr (forwarded to ours).
    printed: Arc<AtomicBool>,
    /// Closed (disconnected) when the child's stderr reaches its end.
    stderr_done: mpsc::Receiver<()>,
}

/// Copy the child's stderr to ours as it comes, noting whether it wrote
/// anything; the returned receiver disconnects at its end.
fn forward_stderr(mut from: std::process::ChildStderr, printed: Arc<AtomicBool>) -> mpsc::Receiver<()> {
    let (done, rx) = mpsc::channel::<()>();
    std::thread::spawn(move || {
        let _done = done;
        let mut buf = [0u8; 4096];
        while let Ok(n @ 1..) = from.read(&mut buf) {
            printed.store(true, Ordering::Relaxed);
            let mut err = std::io::stderr().lock();
            let _ = err.write_all(&buf[..n]);
            let _ = err.flush();
        }
    });
    rx
}

/// In the child, before exec: die with SIGTERM when the spawning thread's
/// process goes away, and exit at once if it already has.
fn die_with_parent(cmd: &mut Command) {
    let parent = std::process::id();
    // SAFETY: the closure runs between fork and exec and calls only
    // async-signal-safe functions (prctl, getppid, _exit).
    unsafe {
        cmd.pre_exec(move || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM as libc::c_ulong) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            if libc::getppid() as u32 != parent {
                libc::_exit(1);
            }
            Ok(())
        });
    }
}

impl ChildNode {
    /// Start `exe node <name> --prefix <prefix> --parent-pid <pid> [extra…]`
    /// (and `--realtime` when this process applied it: see
    /// [`super::realtime`]), hand it the scenario on stdin and wait for its
    /// "ready" line (giving up within [`SLICE`] of `stop` being set). A
    /// `realtime {json}` line before it is the node's report of what it got,
    /// kept for the run's summary ([`super::realtime::take_node_report`]).
    pub fn spawn(
        exe: &Path,
        name: &'static str,
        prefix: &str,
        extra: &[String],
        scenario_toml: &str,
        stop: Option<&AtomicBool>,
    ) -> Result<Self, RunError> {
        let fail = |message: String| RunError::Spawn { node: name, message };
        let mut cmd = Command::new(exe);
        cmd.arg("node")
            .arg(name)
            .arg("--prefix")
            .arg(prefix)
            .arg("--parent-pid")
            .arg(std::process::id().to_string())
            .args(extra)
            .args(super::realtime::requested().then_some("--realtime"))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            // Out of the terminal's process group: Ctrl-C reaches only the
            // scheduler, which stops the children itself.
            .process_group(0);
        die_with_parent(&mut cmd);
        let mut child = cmd.spawn().map_err(|e| fail(format!("{}: {e}", exe.display())))?;
        register_child(child.id());
        let (stdin, stdout, stderr) = (child.stdin.take(), child.stdout.take(), child.stderr.take());
        let printed = Arc::new(AtomicBool::new(false));
        let stderr_done = match stderr {
            Some(e) => forward_stderr(e, Arc::clone(&printed)),
            None => mpsc::channel().1,
        };
        let mut node = Self { name, child, reaped: false, signalled: None, end: None, printed, stderr_done };
        let (Some(mut stdin), Some(stdout)) = (stdin, stdout) else {
            node.kill();
            return Err(fail("no pipe to the child".into()));
        };
        if let Err(e) = stdin.write_all(scenario_toml.as_bytes()) {
            node.kill();
            return Err(fail(format!("writing the scenario: {e}")));
        }
        drop(stdin);
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            loop {
                let mut line = String::new();
                let _ = reader.read_line(&mut line);
                let last = super::realtime::parse_report_line(&line).is_none();
                if tx.send(line).is_err() || last {
                    return;
                }
            }
        });
        let start = Instant::now();
        loop {
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                node.kill();
                return Err(RunError::Interrupted { tick: 0 });
            }
            match rx.recv_timeout(SLICE) {
                Ok(line) if line.trim() == "ready" => return Ok(node),
                Ok(line) if line.starts_with("realtime ") => {
                    if let Some(got) = super::realtime::parse_report_line(&line) {
                        super::realtime::record_node_report(node.pid(), got);
                    }
                }
                Ok(_) | Err(mpsc::RecvTimeoutError::Disconnected) => {
                    let status = node.wait().map(|s| s.to_string()).unwrap_or_default();
                    return Err(node.died(status));
                }
                Err(mpsc::RecvTimeoutError::Timeout) if start.elapsed() >= READY_TIMEOUT => {
                    node.kill();
                    return Err(fail(format!("not ready after {} s", READY_TIMEOUT.as_secs())));
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
            }
        }
    }

    /// The child's pid.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// How the child ended (None while it runs).
    pub fn end(&self) -> Option<&ChildEnd> {
        self.end.as_ref()
    }

    fn wait(&mut self) -> std::io::Result<std::process::ExitStatus> {
        let s = self.child.wait();
        if let Ok(status) = &s {
            self.mark_reaped(status);
        }
        s
    }

    fn mark_reaped(&mut self, status: &std::process::ExitStatus) {
        if !self.reaped {
            self.reaped = true;
            unregister_child(self.child.id());
            self.end = Some(match self.signalled {
                Some(libc::SIGKILL) => ChildEnd::Killed,
                Some(_) => ChildEnd::AfterSigterm(status.to_string()),
                None if status.success() => ChildEnd::OnTheStop,
                None => ChildEnd::Died(status.to_string()),
            });
        }
    }

    /// Whether the child has exited (and is reaped).
    pub(super) fn exited(&mut self) -> Option<std::process::ExitStatus> {
        match self.child.try_wait() {
            Ok(Some(status)) => {
                self.mark_reaped(&status);
                Some(status)
            }
            _ => None,
        }
    }

    /// The error for this child's death with `status`, once its last
    /// messages are through: whether it printed any decides what it says.
    fn died(&self, status: String) -> RunError {
        let _ = self.stderr_done.recv_timeout(LAST_WORDS);
        let output = match self.printed.load(Ordering::Relaxed) {
            true => NodeOutput::Above,
            false => NodeOutput::Nothing,
        };
        RunError::PeerDied { node: self.name, status, output }
    }

    /// Err if the child has exited.
    pub fn check_alive(&mut self) -> Result<(), RunError> {
        match self.exited() {
            Some(status) => Err(self.died(status.to_string())),
            None => Ok(()),
        }
    }

    pub(super) fn signal(&mut self, sig: libc::c_int) {
        if !self.reaped {
            self.signalled = Some(sig);
            // SAFETY: kill only sends a signal to our own, not yet reaped child.
            unsafe { libc::kill(self.child.id() as libc::pid_t, sig) };
        }
    }

    pub(super) fn kill(&mut self) {
        if !self.reaped {
            self.signalled = Some(libc::SIGKILL);
            let _ = self.child.kill();
            let _ = self.wait();
        }
    }
}
