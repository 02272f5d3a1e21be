//! The learning thread pool: one rayon pool with a worker per core (or
//! `DAMMP_THREADS`), entered once per training step or sampling call so that the
//! products inside split their work without a cross-thread hand-off each.

use std::sync::OnceLock;

fn pool() -> &'static rayon::ThreadPool {
    static POOL: OnceLock<rayon::ThreadPool> = OnceLock::new();
    POOL.get_or_init(|| {
        let threads = std::env::var("DAMMP_THREADS")
            .ok()
            .and_then(|v| v.parse::<usize>().ok())
            .filter(|&n| n > 0)
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("dammp-learn-{i}"))
            .build()
            .expect("the learning thread pool starts")
    })
}

/// Number of workers of the learning pool.
pub fn threads() -> usize {
    pool().current_num_threads()
}

/// Runs `f` on a worker of the learning pool (directly when already on one).
pub fn install<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    pool().install(f)
}

/// Runs `f(0) .. f(parts - 1)` in parallel on the learning pool.
pub fn for_each_part(parts: usize, f: impl Fn(usize) + Sync) {
    if parts <= 1 {
        return f(0);
    }
    pool().install(|| {
        rayon::scope(|s| {
            let f = &f;
            for p in 1..parts {
                s.spawn(move |_| f(p));
            }
            f(0);
        })
    });
}
