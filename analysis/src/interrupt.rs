//! Stopping a study from outside: the caller raises a flag (Python does on Ctrl-C) that
//! the analysis reads at each stage, at each step of a tracking run and in every parallel
//! task, so that a study stops within about one task's time with
//! [`AnalysisError::Interrupted`].
//!
//! The flag is scoped to the thread that runs the study ([`watching`]): nothing in the
//! study's options or signatures changes, and a study run without one is never stopped.

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::AnalysisError;

thread_local! {
    static FLAG: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

/// Runs `work` on this thread with `flag` watched: once another thread sets it, the
/// analysis `work` runs returns [`AnalysisError::Interrupted`] at its next check.
///
/// # Example
/// ```
/// use std::sync::Arc;
/// use std::sync::atomic::AtomicBool;
/// use nullspace_runtime::DhArm;
/// use nullspace_analysis::{interrupt, AnalysisError, Study, StudyOptions};
/// let raised = Arc::new(AtomicBool::new(true)); // raised before it starts
/// let run = interrupt::watching(raised, || Study::run(&DhArm::paper(), &StudyOptions::paper(7.5)));
/// assert!(matches!(run, Err(AnalysisError::Interrupted)));
/// ```
pub fn watching<T>(flag: Arc<AtomicBool>, work: impl FnOnce() -> T) -> T {
    let before = FLAG.with(|f| f.replace(Some(flag)));
    let out = work();
    FLAG.with(|f| *f.borrow_mut() = before);
    out
}

/// The flag this thread watches, if any.
fn current() -> Option<Arc<AtomicBool>> {
    FLAG.with(|f| f.borrow().clone())
}

/// `Err(Interrupted)` once the flag this thread watches is raised; `Ok` without one.
///
/// # Example
/// ```
/// use std::sync::Arc;
/// use std::sync::atomic::AtomicBool;
/// use nullspace_analysis::interrupt::{check, watching};
/// assert!(check().is_ok());
/// assert!(watching(Arc::new(AtomicBool::new(true)), check).is_err());
/// ```
pub fn check() -> Result<(), AnalysisError> {
    // (no clone of the Arc: this runs at every step of a tracking run)
    let raised = FLAG.with(|f| {
        f.borrow()
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    });
    if raised {
        return Err(AnalysisError::Interrupted);
    }
    Ok(())
}

/// `f(0), …, f(count − 1)` in parallel and in index order, as
/// `nullspace_runtime::parallel::map`, each task watching this thread's flag (so that the
/// analysis inside a task stops too); once the flag is raised the tasks not yet started
/// are skipped and the whole is `Err(Interrupted)`.
///
/// # Example
/// ```
/// use std::sync::Arc;
/// use std::sync::atomic::AtomicBool;
/// use nullspace_analysis::interrupt::{check, map, watching};
/// assert_eq!(map(3, |i| i * i).unwrap(), vec![0, 1, 4]);
/// // a task sees the flag of the thread that started the map
/// let inner = watching(Arc::new(AtomicBool::new(false)), || map(2, |_| check().is_ok()));
/// assert_eq!(inner.unwrap(), vec![true, true]);
/// assert!(watching(Arc::new(AtomicBool::new(true)), || map(2, |i| i)).is_err());
/// ```
pub fn map<U: Send>(count: usize, f: impl Fn(usize) -> U + Sync) -> Result<Vec<U>, AnalysisError> {
    let Some(flag) = current() else {
        return Ok(nullspace_runtime::parallel::map(count, f));
    };
    let raised = || flag.load(Ordering::Relaxed);
    let out = nullspace_runtime::parallel::map(count, |i| {
        (!raised()).then(|| watching(flag.clone(), || f(i)))
    });
    if raised() {
        return Err(AnalysisError::Interrupted);
    }
    // not raised after the map, so not before any task: every task ran
    Ok(out.into_iter().flatten().collect())
}
