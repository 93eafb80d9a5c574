//! Deterministic parallelism: work is cut into chunks of a fixed size, independent of the
//! number of threads, and partial results are combined in chunk order. A run gives the same
//! bits on any number of threads.

use rayon::prelude::*;
use std::ops::AddAssign;

/// Items per chunk of parallel work.
pub const CHUNK: usize = 256;

/// Length of each thread's piece when `n` items are cut into one contiguous piece per thread
/// of the current pool, a whole number of chunks. The passes over bodies and spheres of a
/// step (staleness of the lists, domain check, integration, sphere placement) cut them this
/// way, so a thread works on the same bodies in every pass and their data stay in its core's
/// cache: cut differently in each pass, or in small chunks taken by whichever thread was
/// free, they moved between the cores every pass, and two threads ran no faster than one
/// (the force pass has its own cut, [`crate::contact::partition::Partition`], near this one).
pub fn piece(n: usize) -> usize {
    n.div_ceil(CHUNK)
        .div_ceil(rayon::current_num_threads())
        .max(1)
        * CHUNK
}

/// Sum of `f(i)` for i in 0..n, added within chunks in index order and then chunk by chunk.
pub fn sum<T, F>(n: usize, f: F) -> T
where
    T: Send + Default + AddAssign,
    F: Fn(usize) -> T + Sync,
{
    let partials = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut acc = T::default();
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                acc += f(i);
            }
            acc
        })
        .collect::<Vec<T>>();
    add_in_order(partials)
}

/// The sum of `parts`, added one after the other in their order.
pub fn add_in_order<T: Default + AddAssign>(parts: impl IntoIterator<Item = T>) -> T {
    let mut total = T::default();
    for p in parts {
        total += p;
    }
    total
}

/// Cuts `items` into the consecutive `ranges` (which start at 0 and cover it), one mutable
/// part per range, so that each piece of a parallel pass owns its own.
pub fn cut<T>(
    mut items: &mut [T],
    ranges: impl Iterator<Item = std::ops::Range<usize>>,
) -> Vec<&mut [T]> {
    let mut parts = Vec::new();
    for r in ranges {
        let (head, tail) = std::mem::take(&mut items).split_at_mut(r.len());
        parts.push(head);
        items = tail;
    }
    parts
}

/// Runs `f` inside a pool of `threads` threads (0: one per core), so that the parallel
/// stages of the step run on the pool's own threads without a hand-over per call.
pub fn with_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> Result<T, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("cannot start {threads} threads: {e}"))?;
    Ok(pool.install(f))
}
