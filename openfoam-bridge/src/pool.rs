//! The bridge's thread pool: every call runs on it ([`crate::error::guard`]).
//!
//! A parallel loop started from a thread outside a rayon pool (OpenFOAM's main thread) hands
//! its work to the pool and sleeps until it is done, once per loop. A coupled step makes a
//! few hundred such loops; on a busy 2-core machine each hand-off costs a wake-up of the
//! workers and then of the caller, and they added up to a third of the library's time in
//! vpmPisoFoam (the convected vortex: 8–11 ms a step against 5 ms for the same work inside
//! the pool, `vpm bench --coupled`). Running the whole call on the pool makes one hand-off
//! per call; the loops inside then split work among the workers directly. The particle
//! sampler of the advance (C++) is then called from a worker thread, never from two at once.

use crate::fpenv::FpTrapsMasked;
use rayon::ThreadPool;
use std::sync::OnceLock;

static POOL: OnceLock<ThreadPool> = OnceLock::new();

/// The pool, started on first use with a worker per core unless [`start`] sized it before.
fn pool() -> &'static ThreadPool {
    POOL.get_or_init(|| build(0))
}

/// A pool of `threads` workers (0: one per core). rayon's workers inherit the FP
/// environment of the thread that starts them, which might trap; each masks traps for good
/// when it starts ([`crate::fpenv`]).
fn build(threads: usize) -> ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("vpm-{i}"))
        .start_handler(|_| std::mem::forget(FpTrapsMasked::new()))
        .build()
        .unwrap_or_else(|_| {
            // A pool of one thread if the system refuses more (still off the caller).
            rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("one worker thread")
        })
}

/// Start the pool with `threads` workers, if no call has started it yet (the first
/// solver of a process sizes it: `[parallel] threads`); returns its size.
pub fn start(threads: usize) -> usize {
    POOL.get_or_init(|| build(threads.max(1))).current_num_threads()
}

/// The pool's workers.
pub fn threads() -> usize {
    pool().current_num_threads()
}

/// Run `body` on the pool and wait for it.
pub fn install<T: Send>(body: impl FnOnce() -> T + Send) -> T {
    pool().install(body)
}
