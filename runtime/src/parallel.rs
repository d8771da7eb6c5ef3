//! Work by index on rayon's threads, through one closure type: `&dyn Fn(usize)`. Rayon's
//! generic machinery (jobs, splitting, the bridge) is then compiled once for every caller,
//! not once per call site and arm shape: in the commands crate, which instantiates the
//! analysis for nine shapes, it was 17 % of the LLVM IR.

use std::sync::Mutex;

use rayon::prelude::*;

/// `f(0), f(1), …, f(count − 1)` computed in parallel, returned in index order (so the
/// result is the one a sequential loop gives).
///
/// # Example
/// ```
/// let squares = nullspace_runtime::parallel::map(1000, |i| i * i);
/// assert_eq!(squares, (0..1000).map(|i| i * i).collect::<Vec<_>>());
/// ```
pub fn map<U: Send>(count: usize, f: impl Fn(usize) -> U + Sync) -> Vec<U> {
    // one task is not worth the pool (nor its start-up, on the first call)
    if count == 1 {
        return vec![f(0)];
    }
    let slots: Vec<Mutex<Option<U>>> = (0..count).map(|_| Mutex::new(None)).collect();
    for_each(count, &|i| {
        let u = f(i);
        // a slot is written once, by the one task that has its index: never contended,
        // and never poisoned (a panic in `f` ends the whole call)
        if let Ok(mut slot) = slots[i].lock() {
            *slot = Some(u);
        }
    });
    slots
        .into_iter()
        .map(|s| {
            s.into_inner()
                .ok()
                .flatten()
                .expect("rayon ran every index once")
        })
        .collect()
}

/// How many tasks run at once: the size of rayon's pool (`RAYON_NUM_THREADS`, else the
/// machine's cores).
///
/// # Example
/// ```
/// assert!(nullspace_runtime::parallel::threads() >= 1);
/// ```
pub fn threads() -> usize {
    rayon::current_num_threads()
}

/// `f(i)` for every `i < count`, in parallel.
///
/// # Example
/// ```
/// use std::sync::atomic::{AtomicUsize, Ordering};
/// let sum = AtomicUsize::new(0);
/// nullspace_runtime::parallel::for_each(100, &|i| { sum.fetch_add(i, Ordering::Relaxed); });
/// assert_eq!(sum.into_inner(), 4950);
/// ```
pub fn for_each(count: usize, f: &(dyn Fn(usize) + Sync)) {
    (0..count).into_par_iter().for_each(f);
}
