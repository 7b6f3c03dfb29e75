//! glibc's allocator, kept from handing the learner's memory back to the kernel.
//!
//! Candle allocates a fresh buffer for every tensor it computes, and a PPO update's tensors
//! (8,192 rows of 128 values for Sawyer-Peg) are megabytes each. By default glibc serves those
//! with `mmap` (or trims them off the heap's top) and unmaps them on free, so each new tensor
//! page-faults its memory in again: in a profile of a Sawyer-Peg claim run about a fifth of the
//! samples were page faults, and a short PPO run spent 2.3 s of its 7 s of CPU in the kernel
//! (0.1 s with the thresholds below; docs/speed.md). Raising both thresholds keeps freed buffers
//! in the heap for reuse; the cost is a few megabytes of resident memory. Allocation never
//! changes a result, only where memory comes from.

/// Blocks this size and larger are still `mmap`ed, and freed space above it at the heap's top
/// is returned to the kernel (256 MiB: larger than any tensor of the protocol's runs).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const THRESHOLD: libc::c_int = 256 << 20;

/// Raises glibc's `mmap` and trim thresholds, unless `GLIBC_TUNABLES` sets malloc tunables of its
/// own (the user's choice wins). Called first in `main`, before any thread starts.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        let user_tuned = std::env::var("GLIBC_TUNABLES").is_ok_and(|t| t.contains("glibc.malloc."));
        if !user_tuned {
            // SAFETY: mallopt only changes allocator parameters; no allocation is in flight
            // on another thread (none has started).
            unsafe {
                libc::mallopt(libc::M_MMAP_THRESHOLD, THRESHOLD);
                libc::mallopt(libc::M_TRIM_THRESHOLD, THRESHOLD);
            }
        }
    }
}
