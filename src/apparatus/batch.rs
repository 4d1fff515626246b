//! Many independent runs at once: the validation's mixes, a fit's trial runs, a sweep's grid.
//!
//! A scene of 1-20k particles does not fill two cores: its parallel loops are short, and the
//! second thread gains 1.2-1.6x (docs/BENCHMARKS.md). Independent runs side by side, one
//! thread each, gain close to the core count instead. Each worker thread runs its items on a
//! rayon pool of its own with one thread, so a run is the same to the bit as alone (every
//! parallel sum of the engine is chunked independently of the thread count).

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Runs `work(k, &items[k])` for every item on `jobs` threads (at least 1, at most the item
/// count), each on a one-thread rayon pool, calling `done(k, &result)` as each finishes (from
/// the thread that ran it, one at a time); returns the results in the items' order.
pub fn run_concurrently<T: Sync, R: Send>(
    items: &[T],
    jobs: usize,
    work: impl Fn(usize, &T) -> R + Sync,
    done: impl FnMut(usize, &R) + Send,
) -> Vec<R> {
    let jobs = jobs.clamp(1, items.len().max(1));
    let next = AtomicUsize::new(0);
    let done = Mutex::new(done);
    let results: Vec<Mutex<Option<R>>> = items.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                // A pool that cannot be built leaves the run to the global pool: slower, not
                // wrong.
                let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().ok();
                loop {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    let Some(item) = items.get(k) else { return };
                    let result = match &pool {
                        Some(pool) => pool.install(|| work(k, item)),
                        None => work(k, item),
                    };
                    if let Ok(mut done) = done.lock() {
                        done(k, &result);
                    }
                    if let Ok(mut slot) = results[k].lock() {
                        *slot = Some(result);
                    }
                }
            });
        }
    });
    results
        .into_iter()
        .map(|slot| {
            slot.into_inner()
                .ok()
                .flatten()
                .expect("every item was run: the workers stop only when none is left")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_back_in_order_whatever_the_job_count() {
        let items: Vec<u64> = (0..37).collect();
        for jobs in [0, 1, 2, 5, 100] {
            let mut seen = Vec::new();
            let out =
                run_concurrently(&items, jobs, |k, &x| (k as u64, x * x), |k, _| seen.push(k));
            assert_eq!(out, items.iter().map(|&x| (x, x * x)).collect::<Vec<_>>());
            seen.sort();
            assert_eq!(seen, (0..37).collect::<Vec<_>>());
        }
        assert!(run_concurrently(&[] as &[u8], 2, |_, _| 0, |_, _| {}).is_empty());
    }

    #[test]
    fn each_run_has_one_thread() {
        let out = run_concurrently(&[1, 2, 3], 2, |_, _| rayon::current_num_threads(), |_, _| {});
        assert_eq!(out, vec![1, 1, 1]);
    }
}
