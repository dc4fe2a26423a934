//! The run's node processes as one set: liveness of all, the shutdown that
//! stops them all at once (stop message, then SIGTERM, then SIGKILL), and a
//! line saying how each ended.

use super::spawn::{ChildEnd, ChildNode};
use crate::run_error::RunError;
use std::time::{Duration, Instant};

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

    /// Wait up to `grace` for every child to exit; true if all have.
    fn wait_all(&mut self, grace: Duration) -> bool {
        let start = Instant::now();
        loop {
            let running = self.nodes.iter_mut().map(|c| c.exited().is_none()).filter(|r| *r).count();
            if running == 0 {
                return true;
            }
            if start.elapsed() >= grace {
                return false;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// Stop every child at once: give them `grace` to act on the stop
    /// message already sent, then SIGTERM all that remain, then after
    /// another `grace` SIGKILL the rest. Every child is reaped on return,
    /// and its [`ChildNode::end`] says how it ended.
    pub fn shutdown(&mut self, grace: Duration) {
        if self.wait_all(grace) {
            return;
        }
        self.nodes.iter_mut().for_each(|c| c.signal(libc::SIGTERM));
        if self.wait_all(grace) {
            return;
        }
        self.nodes.iter_mut().for_each(|c| c.kill());
    }

    /// After [`Self::shutdown`]: how each child ended, in one line (None
    /// when every one ended on the stop message, as a run's end should).
    pub fn ends_line(&self) -> Option<String> {
        let ends: Vec<_> = self.nodes.iter().filter_map(|c| c.end().map(|e| (c.name, e))).collect();
        if ends.iter().all(|(_, e)| **e == ChildEnd::OnTheStop) {
            return None;
        }
        let each: Vec<String> = ends.iter().map(|(name, e)| format!("the {name} {e}")).collect();
        Some(format!("how the node processes ended: {}", each.join("; ")))
    }
}

impl Drop for ChildSet {
    fn drop(&mut self) {
        for c in &mut self.nodes {
            if c.exited().is_none() {
                c.kill();
            }
        }
    }
}
