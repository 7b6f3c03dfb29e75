//! Worker threads: the same per-env work on one thread or on a rayon pool, in env order.

use rayon::prelude::*;

/// Runs per-env closures sequentially (one thread) or on a private rayon pool.
///
/// Results come back in env order and each env's work depends only on that env's state, so
/// every thread count gives bit-identical results.
pub struct Workers {
    pool: Option<rayon::ThreadPool>,
    threads: usize,
}

impl Workers {
    /// `threads` worker threads (1 runs inline, without a pool).
    pub fn new(threads: usize) -> Result<Self, rayon::ThreadPoolBuildError> {
        let threads = threads.max(1);
        let pool = if threads == 1 {
            None
        } else {
            Some(rayon::ThreadPoolBuilder::new().num_threads(threads).build()?)
        };
        Ok(Self { pool, threads })
    }

    /// Number of threads.
    pub fn threads(&self) -> usize {
        self.threads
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
            None => a
                .iter_mut()
                .zip(b.iter_mut())
                .zip(c.iter())
                .enumerate()
                .map(|(i, ((a, b), c))| f(i, a, b, c))
                .collect(),
            Some(pool) => pool.install(|| {
                a.par_iter_mut()
                    .zip(b.par_iter_mut())
                    .zip(c.par_iter())
                    .enumerate()
                    .map(|(i, ((a, b), c))| f(i, a, b, c))
                    .collect()
            }),
        }
    }
}
