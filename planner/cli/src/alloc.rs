//! Allocator tuning for the `strata` process (the libraries leave the allocator alone).
//!
//! glibc's `malloc` serves blocks above its *mmap threshold* (128 KiB at start) with their own
//! mappings, returned to the system on `free`, but it raises the threshold to the size of each
//! such block freed. The BCH solver builds and drops one tape per multidegree class (hundreds
//! of KiB each), so after the first class every tape comes from the heap arenas instead, and
//! the freed pages stay resident: about 1.5 MB of the peak at degree 20 and 5 MB at degree
//! 22 (BENCHMARKS.md). A fixed threshold keeps the large blocks on their own mappings.

/// Fix glibc's mmap threshold at 64 KiB (no effect with other C libraries).
pub fn tune() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        const M_MMAP_THRESHOLD: std::os::raw::c_int = -3;
        extern "C" {
            fn mallopt(
                param: std::os::raw::c_int,
                value: std::os::raw::c_int,
            ) -> std::os::raw::c_int;
        }
        // SAFETY: `mallopt` only sets an allocator parameter; any value is accepted or refused
        // (return 0), and it is called before any thread is started.
        unsafe {
            mallopt(M_MMAP_THRESHOLD, 64 * 1024);
        }
    }
}
