//! The CPU time this thread has used: the fuzz targets' time limits count the work of one
//! input, not the time a busy machine kept the process waiting (a wall-clock limit fired on a
//! 0.75 s input that waited 11 s beside two compilers on two cores).

/// Seconds of CPU time used by the calling thread (`CLOCK_THREAD_CPUTIME_ID`).
pub fn thread_seconds() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec and the clock id is a constant libc defines.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}
