//! The process's CPU time (user + system of every thread), the cost that steal from other
//! guests does not inflate (docs/design.md §5.13), read around every timed stage of a step.

use std::time::Duration;

/// The CPU time the process has used so far (`CLOCK_PROCESS_CPUTIME_ID`); zero where the
/// clock cannot be read.
pub fn process_cpu_time() -> Duration {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid timespec for clock_gettime to write.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) } == 0;
    if !ok {
        return Duration::ZERO;
    }
    Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}
