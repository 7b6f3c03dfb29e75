//! Worker threads: the same per-env work on one thread or on a rayon pool, in env order.

use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};
use std::time::Instant;

use rayon::prelude::*;

/// Below this much work per call, handing envs to other threads costs more than it saves.
const MIN_PARALLEL_NANOS: u128 = 40_000;
/// Calls timed on one thread before deciding whether the pool pays.
const PROBE_CALLS: u32 = 16;

/// When the pool is used.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Parallelism {
    /// Time the first calls inline and use the pool only if they are slow enough to gain.
    #[default]
    Adaptive,
    /// Always use the pool when there is more than one thread (tests of thread independence).
    Always,
}

/// Runs per-env closures sequentially or on a private rayon pool.
///
/// Results come back in env order and each env's work depends only on that env's state, so
/// every thread count gives bit-identical results. With more than one thread, the first calls
/// run inline and are timed; the pool is used from then on only if a call takes long enough
/// for threads to pay (cheap toy tasks stay on one thread). Which path runs never changes a
/// result, only the speed.
pub struct Workers {
    pool: Option<rayon::ThreadPool>,
    threads: usize,
    policy: Parallelism,
    /// Calls timed so far and their total nanoseconds (atomics: a `&Workers` may cross
    /// threads, as when the Python bindings release the GIL).
    probe: (AtomicU32, AtomicU64),
}

impl Workers {
    /// `threads` worker threads (1 runs inline, without a pool), adaptive use of the pool.
    pub fn new(threads: usize) -> Result<Self, rayon::ThreadPoolBuildError> {
        Self::with_policy(threads, Parallelism::Adaptive)
    }

    /// `threads` worker threads with the given pool policy.
    pub fn with_policy(
        threads: usize,
        policy: Parallelism,
    ) -> Result<Self, rayon::ThreadPoolBuildError> {
        let threads = threads.max(1);
        let pool = if threads == 1 {
            None
        } else {
            Some(rayon::ThreadPoolBuilder::new().num_threads(threads).build()?)
        };
        Ok(Self { pool, threads, policy, probe: (AtomicU32::new(0), AtomicU64::new(0)) })
    }

    /// Number of threads.
    pub fn threads(&self) -> usize {
        self.threads
    }

    fn use_pool(&self) -> bool {
        if self.policy == Parallelism::Always {
            return true;
        }
        let calls = self.probe.0.load(Ordering::Relaxed);
        let nanos = u128::from(self.probe.1.load(Ordering::Relaxed));
        calls >= PROBE_CALLS && nanos / u128::from(PROBE_CALLS) >= MIN_PARALLEL_NANOS
    }

    /// Calls `f(i, &mut a[i], &mut b[i], &c[i])` for every `i` and collects the results in order.
    pub fn map3<A, B, C, R, F>(&self, a: &mut [A], b: &mut [B], c: &[C], f: F) -> Vec<R>
    where
        A: Send,
        B: Send,
        C: Sync,
        R: Send,
        F: Fn(usize, &mut A, &mut B, &C) -> R + Sync + Send,
    {
        assert!(a.len() == b.len() && b.len() == c.len(), "per-env slices differ in length");
        match &self.pool {
            Some(pool) if self.use_pool() => pool.install(|| {
                a.par_iter_mut()
                    .zip(b.par_iter_mut())
                    .zip(c.par_iter())
                    .enumerate()
                    .map(|(i, ((a, b), c))| f(i, a, b, c))
                    .collect()
            }),
            _ => {
                let start = self.pool.as_ref().map(|_| Instant::now());
                let out = a
                    .iter_mut()
                    .zip(b.iter_mut())
                    .zip(c.iter())
                    .enumerate()
                    .map(|(i, ((a, b), c))| f(i, a, b, c))
                    .collect();
                if let Some(t) = start {
                    if self.probe.0.load(Ordering::Relaxed) < PROBE_CALLS {
                        let nanos = u64::try_from(t.elapsed().as_nanos()).unwrap_or(u64::MAX);
                        self.probe.1.fetch_add(nanos, Ordering::Relaxed);
                        self.probe.0.fetch_add(1, Ordering::Relaxed);
                    }
                }
                out
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heavy_work_moves_to_the_pool_and_results_stay_in_order() {
        let w = Workers::new(2).unwrap();
        let mut a: Vec<u64> = (0..8).collect();
        let mut b = vec![0u64; 8];
        let c = vec![(); 8];
        for _ in 0..PROBE_CALLS + 2 {
            let out = w.map3(&mut a, &mut b, &c, |i, x, y, _| {
                std::thread::sleep(std::time::Duration::from_micros(10));
                *y += *x;
                i
            });
            assert_eq!(out, (0..8).collect::<Vec<_>>());
        }
        assert!(w.use_pool());
        assert_eq!(b, (0..8).map(|x| x * (u64::from(PROBE_CALLS) + 2)).collect::<Vec<_>>());
    }

    #[test]
    fn cheap_work_stays_inline() {
        let w = Workers::new(2).unwrap();
        let (mut a, mut b, c) = (vec![1u8; 4], vec![0u8; 4], vec![(); 4]);
        for _ in 0..PROBE_CALLS + 2 {
            w.map3(&mut a, &mut b, &c, |_, x, y, _| *y = *x);
        }
        assert!(!w.use_pool());
    }
}
