//! The process's renderers: one per core, shared by every env that renders.
//!
//! llvmpipe's front end (vertex shading, clipping, binning) runs on the thread that submits, so
//! one renderer behind one lock serialises every env's frame onto one core. The pool holds up
//! to one renderer (its own device and llvmpipe context) per core, opened when a render finds
//! every open one busy: the K envs of a lockstep stepping on several harness threads render in
//! parallel. Every renderer draws the same pixels for the same request (same driver, same
//! shaders), so which one serves a frame never changes a result.

use std::sync::{Mutex, MutexGuard, OnceLock};

use super::gpu::{AdapterFacts, RenderError};
use super::renderer::{Frame, Renderer};
use super::scene::{Scene, View};

/// Environment variable: how many renderers the pool may open (default: the number of cores,
/// at most [`MAX_RENDERERS`]).
pub const RENDERERS_ENV: &str = "SPP_BENCH_RENDERERS";
/// Most renderers a pool opens.
pub const MAX_RENDERERS: usize = 16;

type Slot = OnceLock<Result<Mutex<Renderer>, String>>;

/// Up to one renderer per core, each opened on first need.
pub struct RenderPool {
    slots: Vec<Slot>,
}

fn lock(m: &Mutex<Renderer>) -> MutexGuard<'_, Renderer> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// The pool size `SPP_BENCH_RENDERERS` asks for, or the core count.
fn pool_size() -> Result<usize, RenderError> {
    match std::env::var(RENDERERS_ENV) {
        Ok(v) if !v.trim().is_empty() => match v.trim().parse::<usize>() {
            Ok(n) if (1..=MAX_RENDERERS).contains(&n) => Ok(n),
            _ => Err(RenderError::Request(format!(
                "{RENDERERS_ENV}=`{v}`; accepted: a whole number in 1..={MAX_RENDERERS}"
            ))),
        },
        _ => {
            Ok(std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, MAX_RENDERERS))
        }
    }
}

impl RenderPool {
    /// A pool of at most `size` renderers (at least one), none opened yet.
    pub fn new(size: usize) -> Self {
        Self { slots: (0..size.clamp(1, MAX_RENDERERS)).map(|_| OnceLock::new()).collect() }
    }

    /// How many renderers the pool may open.
    pub fn capacity(&self) -> usize {
        self.slots.len()
    }

    /// How many renderers are open.
    pub fn open_count(&self) -> usize {
        self.slots.iter().filter(|s| matches!(s.get(), Some(Ok(_)))).count()
    }

    fn open_slot(slot: &Slot) -> Result<&Mutex<Renderer>, RenderError> {
        slot.get_or_init(|| Renderer::new().map(Mutex::new).map_err(|e| e.to_string()))
            .as_ref()
            .map_err(|e| RenderError::Shared(e.clone()))
    }

    /// The first renderer, opened if need be: its failure is the pool's (no device at all).
    pub fn first(&self) -> Result<&Mutex<Renderer>, RenderError> {
        Self::open_slot(&self.slots[0])
    }

    /// A renderer to draw on: a free open one, else a newly opened one while the pool has
    /// room, else (every one busy) the one this thread's turn falls on, waited for.
    pub fn acquire(&self) -> Result<MutexGuard<'_, Renderer>, RenderError> {
        let first = self.first()?;
        for slot in &self.slots {
            if let Some(Ok(m)) = slot.get() {
                if let Ok(guard) = m.try_lock() {
                    return Ok(guard);
                }
            }
        }
        for slot in self.slots.iter().filter(|s| s.get().is_none()) {
            // A second device that fails to open (memory) leaves the pool at its open ones.
            if let Ok(m) = Self::open_slot(slot) {
                if let Ok(guard) = m.try_lock() {
                    return Ok(guard);
                }
            }
        }
        let open: Vec<&Mutex<Renderer>> =
            self.slots.iter().filter_map(|s| s.get().and_then(|r| r.as_ref().ok())).collect();
        let turn = thread_turn() % open.len().max(1);
        Ok(lock(open.get(turn).copied().unwrap_or(first)))
    }

    /// Renders the views on a free renderer (see [`Renderer::render`]).
    pub fn render(
        &self,
        scenes: &[Scene],
        views: &[View],
        ids: bool,
    ) -> Result<Vec<Frame>, RenderError> {
        self.acquire()?.render(scenes, views, ids)
    }

    /// The adapter every renderer of the pool runs on.
    pub fn adapter(&self) -> Result<AdapterFacts, RenderError> {
        Ok(lock(self.first()?).adapter().clone())
    }
}

/// A small number per thread, so threads that find every renderer busy spread over them.
fn thread_turn() -> usize {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    thread_local!(static TURN: usize = NEXT.fetch_add(1, Ordering::Relaxed));
    TURN.with(|t| *t)
}

static SHARED: OnceLock<Result<RenderPool, String>> = OnceLock::new();

/// The process's renderer pool, its first renderer opened on first use; an open error (no
/// adapter, a bad `SPP_BENCH_RENDERERS`) is kept and returned to every caller.
pub fn render_pool() -> Result<&'static RenderPool, RenderError> {
    SHARED
        .get_or_init(|| {
            let pool = RenderPool::new(pool_size().map_err(|e| e.to_string())?);
            pool.first().map_err(|e| e.to_string())?;
            Ok(pool)
        })
        .as_ref()
        .map_err(|e| RenderError::Shared(e.clone()))
}
