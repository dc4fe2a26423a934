//! Helpers of the external-node tests: a `finepoint run … --external …`
//! whose stderr is read line by line (for the printed prefix and
//! environment), and the cleanup check of its prefix.
#![allow(dead_code)]

use finepoint_runtime::process::prefix_files;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The binary.
pub const FINEPOINT: &str = env!("CARGO_BIN_EXE_finepoint");

/// The crate root.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// paper-demo with `duration_s`, written into `dir`.
pub fn scenario(dir: &Path, duration_s: f64) -> PathBuf {
    let src = std::fs::read_to_string(root().join("configs/paper-demo.toml")).unwrap();
    assert!(src.contains("duration_s = 600.0"));
    let path = dir.join("scenario.toml");
    std::fs::write(&path, src.replace("duration_s = 600.0", &format!("duration_s = {duration_s:?}"))).unwrap();
    path
}

/// A running `finepoint run` and what it printed so far.
pub struct Run {
    /// The scheduler process.
    pub child: Child,
    lines: mpsc::Receiver<String>,
    /// Every stderr line read so far.
    pub stderr: Vec<String>,
}

impl Run {
    /// Start `finepoint run args…` with stderr read by a thread.
    pub fn start(args: &[&str]) -> Self {
        let mut child = Command::new(FINEPOINT)
            .args(args)
            .current_dir(root())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary starts");
        let err = child.stderr.take().unwrap();
        let (tx, lines) = mpsc::channel();
        std::thread::spawn(move || {
            for l in BufReader::new(err).lines().map_while(Result::ok) {
                if tx.send(l).is_err() {
                    break;
                }
            }
        });
        Self { child, lines, stderr: vec![] }
    }

    /// The scheduler's pid.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Read stderr until a line satisfies `f` (within 30 s); that line.
    pub fn wait_line(&mut self, f: impl Fn(&str) -> bool) -> String {
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(30) {
            if let Ok(l) = self.lines.recv_timeout(Duration::from_millis(100)) {
                self.stderr.push(l.clone());
                if f(&l) {
                    return l;
                }
            }
        }
        panic!("no such line within 30 s; stderr so far:\n{}", self.stderr.join("\n"));
    }

    /// The environment printed for `role`, as (name, value) pairs.
    pub fn environment(&mut self, role: &str) -> Vec<(String, String)> {
        let want = format!("FINEPOINT_ROLE={role} ");
        let line = self.wait_line(|l| l.starts_with("  environment: ") && l.contains(&want));
        line.trim_start_matches("  environment: ")
            .split(' ')
            .map(|kv| {
                let (k, v) = kv.split_once('=').expect("NAME=value");
                (k.to_string(), v.to_string())
            })
            .collect()
    }

    /// Wait for the exit (within `limit`): status, stdout, the whole stderr.
    pub fn finish(mut self, limit: Duration) -> (ExitStatus, String, String) {
        let start = Instant::now();
        let status = loop {
            if let Some(s) = self.child.try_wait().unwrap() {
                break s;
            }
            if start.elapsed() > limit {
                self.child.kill().ok();
                panic!("the run is still going after {limit:?}; stderr:\n{}", self.stderr.join("\n"));
            }
            std::thread::sleep(Duration::from_millis(10));
        };
        while let Ok(l) = self.lines.recv_timeout(Duration::from_millis(500)) {
            self.stderr.push(l);
        }
        let mut out = String::new();
        if let Some(mut o) = self.child.stdout.take() {
            std::io::Read::read_to_string(&mut o, &mut out).ok();
        }
        (status, out, self.stderr.join("\n"))
    }
}

/// The value of `name` in an environment list.
pub fn env_value<'a>(env: &'a [(String, String)], name: &str) -> &'a str {
    &env.iter().find(|(k, _)| k == name).unwrap_or_else(|| panic!("{name} not printed")).1
}

/// Start `examples/python/SCRIPT` with interpreter `py`, the environment
/// the scheduler printed and `extra` variables; stderr piped, stdout dropped.
pub fn start_python(py: &str, script: &str, env: &[(String, String)], extra: &[(&str, &str)]) -> Child {
    Command::new(py)
        .arg(root().join("examples/python").join(script))
        .envs(env.iter().map(|(k, v)| (k.as_str(), v.as_str())))
        .envs(extra.iter().copied())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("python starts")
}

/// Wait for `child` within `limit`; its status and stderr.
pub fn wait_child(mut child: Child, limit: Duration) -> (ExitStatus, String) {
    let start = Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            let o = child.wait_with_output().unwrap();
            return (s, String::from_utf8_lossy(&o.stderr).into_owned());
        }
        if start.elapsed() > limit {
            child.kill().ok();
            let o = child.wait_with_output().unwrap();
            panic!("external process still running after {limit:?}; stderr:\n{}", String::from_utf8_lossy(&o.stderr));
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// summary.json in `dir`.
pub fn summary(dir: &Path) -> serde_json::Value {
    let path = dir.join("summary.json");
    serde_json::from_slice(&std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

/// Nothing of the scheduler `pid`'s run is left in /dev/shm (what is
/// found is removed, so one failure does not leak into other tests).
pub fn assert_clean(pid: u32) {
    let left = prefix_files(&format!("fp{pid}_"));
    for f in &left {
        std::fs::remove_file(f).ok();
    }
    assert!(left.is_empty(), "left behind: {left:?}");
}
