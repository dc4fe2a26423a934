//! Progress display: a bar on stderr when it is a terminal, nothing otherwise.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// A progress bar of `len` steps labelled `what`; hidden unless stderr is a
/// terminal and `enabled`.
pub fn bar(len: u64, what: &str, enabled: bool) -> ProgressBar {
    if !enabled || !std::io::stderr().is_terminal() {
        return ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
    }
    let pb = ProgressBar::new(len);
    let style = ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} {elapsed_precise} (eta {eta})")
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
    pb.set_style(style);
    pb.set_prefix(what.to_string());
    pb
}

/// A run's progress line: the run's thread only counts its ticks (one
/// atomic add, no terminal write on the tick path, which paced mode keeps
/// free of jitter); a thread of its own redraws the bar four times a second.
/// Hidden — no thread, nothing on stderr — unless stderr is a terminal and
/// `enabled`.
pub struct TickProgress {
    ticks: std::sync::Arc<std::sync::atomic::AtomicU64>,
    done: std::sync::Arc<std::sync::atomic::AtomicBool>,
    drawer: Option<std::thread::JoinHandle<()>>,
}

impl TickProgress {
    /// A line for a run of `len` ticks labelled `what`.
    pub fn start(len: u64, what: &str, enabled: bool) -> Self {
        use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
        use std::sync::Arc;
        let ticks = Arc::new(AtomicU64::new(0));
        let done = Arc::new(AtomicBool::new(false));
        let shown = enabled && std::io::stderr().is_terminal();
        let drawer = shown.then(|| {
            let pb = bar(len, what, true);
            let (ticks, done) = (ticks.clone(), done.clone());
            std::thread::spawn(move || {
                while !done.load(Ordering::Relaxed) {
                    pb.set_position(ticks.load(Ordering::Relaxed));
                    std::thread::sleep(std::time::Duration::from_millis(250));
                }
                pb.finish_and_clear();
            })
        });
        Self { ticks, done, drawer }
    }

    /// One more tick done.
    pub fn tick(&self) {
        self.ticks.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }

    /// Clear the line (before the run's summary is printed).
    pub fn finish(mut self) {
        self.stop();
    }

    fn stop(&mut self) {
        self.done.store(true, std::sync::atomic::Ordering::Relaxed);
        if let Some(h) = self.drawer.take() {
            let _ = h.join();
        }
    }
}

impl Drop for TickProgress {
    fn drop(&mut self) {
        self.stop();
    }
}
