//! Spawning the node processes and watching them.

use crate::scheduler::RunError;
use std::io::{BufRead, BufReader, Write};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// How long a child may take to say it is ready.
pub const READY_TIMEOUT: Duration = Duration::from_secs(20);

/// One node process.
pub struct ChildNode {
    /// Which node.
    pub name: &'static str,
    child: Child,
}

impl ChildNode {
    /// Start `exe node <name> --prefix <prefix> [extra…]`, hand it the
    /// scenario on stdin and wait for its "ready" line.
    pub fn spawn(exe: &Path, name: &'static str, prefix: &str, extra: &[String], scenario_toml: &str) -> Result<Self, RunError> {
        let fail = |message: String| RunError::Spawn { node: name, message };
        let mut child = Command::new(exe)
            .arg("node")
            .arg(name)
            .arg("--prefix")
            .arg(prefix)
            .args(extra)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            // Out of the terminal's process group: Ctrl-C reaches only the
            // scheduler, which stops the children itself.
            .process_group(0)
            .spawn()
            .map_err(|e| fail(format!("{}: {e}", exe.display())))?;
        let mut stdin = child.stdin.take().expect("stdin is piped");
        stdin.write_all(scenario_toml.as_bytes()).map_err(|e| fail(format!("writing the scenario: {e}")))?;
        drop(stdin);
        let stdout = child.stdout.take().expect("stdout is piped");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut line = String::new();
            let _ = BufReader::new(stdout).read_line(&mut line);
            let _ = tx.send(line);
        });
        let mut node = Self { name, child };
        match rx.recv_timeout(READY_TIMEOUT) {
            Ok(line) if line.trim() == "ready" => Ok(node),
            Ok(_) => {
                let status = node.child.wait().map(|s| s.to_string()).unwrap_or_default();
                Err(RunError::PeerDied { node: name, status })
            }
            Err(_) => {
                node.kill();
                Err(fail(format!("not ready after {} s", READY_TIMEOUT.as_secs())))
            }
        }
    }

    /// The child's pid.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Err if the child has exited.
    pub fn check_alive(&mut self) -> Result<(), RunError> {
        match self.child.try_wait() {
            Ok(Some(status)) => Err(RunError::PeerDied { node: self.name, status: status.to_string() }),
            _ => Ok(()),
        }
    }

    /// Wait up to `timeout` for a clean exit; kill it otherwise. True if it exited cleanly.
    pub fn finish(&mut self, timeout: Duration) -> bool {
        let start = Instant::now();
        while start.elapsed() < timeout {
            if let Ok(Some(status)) = self.child.try_wait() {
                return status.success();
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        self.kill();
        false
    }

    fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The run's children; any still running when dropped are killed.
#[derive(Default)]
pub struct ChildSet {
    /// The children.
    pub nodes: Vec<ChildNode>,
}

impl ChildSet {
    /// Err if any child has exited.
    pub fn check_alive(&mut self) -> Result<(), RunError> {
        self.nodes.iter_mut().try_for_each(|c| c.check_alive())
    }

    /// The pid of the named child.
    pub fn pid(&self, name: &str) -> Option<u32> {
        self.nodes.iter().find(|c| c.name == name).map(|c| c.pid())
    }
}

impl Drop for ChildSet {
    fn drop(&mut self) {
        for c in &mut self.nodes {
            if !matches!(c.child.try_wait(), Ok(Some(_))) {
                c.kill();
            }
        }
    }
}
