//! Helpers of the robustness tests: the binary as a child process, its own
//! children found through /proc, signals, and the shared-memory check. Every
//! run's iceoryx2 prefix starts with `fp<scheduler pid>_`, so each test
//! checks only its own files and tests may run in parallel.
#![allow(dead_code)]

use finepoint_runtime::process::prefix_files;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// The binary, run from the crate root.
pub fn finepoint() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_finepoint"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// Start `finepoint args…` with piped output.
pub fn spawn(args: &[&str]) -> Child {
    finepoint().args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("the binary starts")
}

/// paper-demo with `duration_s` and extra TOML appended, written into `dir`.
pub fn scenario(dir: &Path, duration_s: f64, extra: &str) -> PathBuf {
    let src = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-demo.toml")).unwrap();
    assert!(src.contains("duration_s = 600.0"));
    let path = dir.join("scenario.toml");
    std::fs::write(&path, src.replace("duration_s = 600.0", &format!("duration_s = {duration_s:?}")) + extra).unwrap();
    path
}

/// Field 4 (ppid) and field 3 (state) of /proc/<pid>/stat.
fn stat(pid: u32) -> Option<(char, u32)> {
    let text = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let after = &text[text.rfind(')')? + 2..];
    let mut f = after.split_whitespace();
    let state = f.next()?.chars().next()?;
    Some((state, f.next()?.parse().ok()?))
}

/// Whether `pid` runs (a zombie does not count).
pub fn alive(pid: u32) -> bool {
    matches!(stat(pid), Some((s, _)) if s != 'Z' && s != 'X')
}

/// The live children of `pid`.
pub fn children_of(pid: u32) -> Vec<u32> {
    let mut out = vec![];
    for e in std::fs::read_dir("/proc").unwrap().flatten() {
        if let Ok(p) = e.file_name().to_string_lossy().parse::<u32>() {
            if matches!(stat(p), Some((s, pp)) if pp == pid && s != 'Z') {
                out.push(p);
            }
        }
    }
    out
}

/// The command line of `pid`, arguments joined by spaces.
pub fn cmdline(pid: u32) -> String {
    std::fs::read(format!("/proc/{pid}/cmdline")).map(|b| String::from_utf8_lossy(&b).replace('\0', " ")).unwrap_or_default()
}

/// Wait until `pid` has both node children; returns (estimator, controller).
pub fn wait_for_nodes(pid: u32) -> (u32, u32) {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(30) {
        let kids = children_of(pid);
        let find = |role: &str| kids.iter().copied().find(|k| cmdline(*k).contains(&format!("node {role}")));
        if let (Some(e), Some(c)) = (find("estimator"), find("controller")) {
            return (e, c);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("the nodes of {pid} did not start");
}

/// Send `sig` to `pid`.
pub fn signal(pid: u32, sig: i32) {
    // SAFETY: kill only sends a signal.
    assert_eq!(unsafe { libc::kill(pid as i32, sig) }, 0, "kill({pid}, {sig})");
}

/// Wait for `child` to exit within `limit`; its status, how long it took and its stderr.
pub fn wait_exit(child: Child, limit: Duration) -> (ExitStatus, Duration, String, String) {
    let start = Instant::now();
    let pid = child.id();
    let mut child = child;
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let o = child.wait_with_output().unwrap();
            let (out, err) = (String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned());
            return (status, start.elapsed(), out, err);
        }
        if start.elapsed() > limit {
            child.kill().ok();
            let o = child.wait_with_output().unwrap();
            panic!("{pid} still running after {limit:?}; stderr:\n{}", String::from_utf8_lossy(&o.stderr));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Nothing of the scheduler `pid`'s runs is left in /dev/shm or /tmp/iceoryx2.
pub fn assert_no_shm(pid: u32) {
    let left = prefix_files(&format!("fp{pid}_"));
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// None of `pids` is alive.
pub fn assert_gone(pids: &[u32]) {
    for p in pids {
        assert!(!alive(*p), "process {p} ({}) is still alive", cmdline(*p));
    }
}

/// summary.json in `dir`.
pub fn summary(dir: &Path) -> serde_json::Value {
    let path = dir.join("summary.json");
    serde_json::from_slice(&std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

/// A Python interpreter that can `import module`: the one `env_var` names
/// (`.ci/run` sets it to a venv it installs into), else `python3` if it has
/// the package; else None after a loud SKIPPED line naming `test` and how
/// to `install` the package.
pub fn python_with(env_var: &str, module: &str, test: &str, install: &str) -> Option<String> {
    for py in std::env::var(env_var).into_iter().chain(["python3".to_string()]) {
        let import = format!("import {module}");
        let ok = Command::new(&py).args(["-c", &import]).stderr(Stdio::null()).status().is_ok_and(|s| s.success());
        if ok {
            return Some(py);
        }
    }
    let package = module.split('.').next().unwrap_or(module);
    eprintln!(
        "\n*** SKIPPED {test}: no Python with the `{package}` package (set {env_var}, or {install}; .ci/run does it) ***\n"
    );
    None
}
