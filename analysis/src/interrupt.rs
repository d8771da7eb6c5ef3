//! Stopping a study from outside: the caller raises a flag (Python does on Ctrl-C) that
//! the analysis reads at each stage, at each step of a tracking run and in every parallel
//! task, so that a study stops within about one task's time with
//! [`AnalysisError::Interrupted`].
//!
//! The flag is scoped to the thread that runs the study ([`watching`]): nothing in the
//! study's options or signatures changes, and a study run without one is never stopped.
//! A study's time limit is watched the same way while a stage under it runs (the maps,
//! the quotient's samples), so that such a stage stops within a task of the limit too.

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use crate::AnalysisError;

/// What this thread watches: the caller's flag, and a study's deadline
/// ([`crate::StudyOptions::time_limit`]) while a stage under it runs.
#[derive(Clone, Default)]
struct Watch {
    flag: Option<Arc<AtomicBool>>,
    deadline: Option<Instant>,
}

impl Watch {
    fn raised(&self) -> bool {
        self.flag
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    }

    fn stopped(&self) -> bool {
        self.raised() || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    fn is_empty(&self) -> bool {
        self.flag.is_none() && self.deadline.is_none()
    }
}

thread_local! {
    static WATCH: RefCell<Watch> = RefCell::new(Watch::default());
}

/// `work` with this thread's watch replaced by `watch`, restored after it.
fn with<T>(watch: Watch, work: impl FnOnce() -> T) -> T {
    let before = WATCH.with(|w| w.replace(watch));
    let out = work();
    WATCH.with(|w| *w.borrow_mut() = before);
    out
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
    let watch = Watch {
        flag: Some(flag),
        ..current()
    };
    with(watch, work)
}

/// Runs `work` with `deadline` watched too (the earlier of it and one already
/// watched): past it, `work`'s checks return [`AnalysisError::Interrupted`], which the
/// study tells from the caller's flag by [`raised`].
pub(crate) fn until<T>(deadline: Option<Instant>, work: impl FnOnce() -> T) -> T {
    let now = current();
    let deadline = now.deadline.into_iter().chain(deadline).min();
    with(Watch { deadline, ..now }, work)
}

/// What this thread watches.
fn current() -> Watch {
    WATCH.with(|w| w.borrow().clone())
}

/// Whether the caller's flag (not a deadline) is raised.
pub(crate) fn raised() -> bool {
    WATCH.with(|w| w.borrow().raised())
}

/// `Err(Interrupted)` once the flag this thread watches is raised (or the deadline of
/// the stage it runs has passed); `Ok` without either.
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
    if WATCH.with(|w| w.borrow().stopped()) {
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
    let watch = current();
    if watch.is_empty() {
        return Ok(nullspace_runtime::parallel::map(count, f));
    }
    let out = nullspace_runtime::parallel::map(count, |i| {
        (!watch.stopped()).then(|| with(watch.clone(), || f(i)))
    });
    if out.iter().any(Option::is_none) || watch.raised() {
        return Err(AnalysisError::Interrupted);
    }
    Ok(out.into_iter().flatten().collect())
}
