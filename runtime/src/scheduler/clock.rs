//! Absolute wall-clock sleeps for paced mode: `clock_nanosleep` on
//! CLOCK_MONOTONIC with TIMER_ABSTIME, so lateness never accumulates.

/// Sleep until CLOCK_MONOTONIC reads `t_ns` (returns at once if it has passed).
pub fn sleep_until_mono_ns(t_ns: u64) {
    let ts = libc::timespec { tv_sec: (t_ns / 1_000_000_000) as libc::time_t, tv_nsec: (t_ns % 1_000_000_000) as libc::c_long };
    loop {
        // SAFETY: clock_nanosleep reads `ts` and writes nothing with TIMER_ABSTIME (remain may be null).
        let rc = unsafe { libc::clock_nanosleep(libc::CLOCK_MONOTONIC, libc::TIMER_ABSTIME, &ts, std::ptr::null_mut()) };
        if rc != libc::EINTR {
            return;
        }
    }
}
