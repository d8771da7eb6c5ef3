//! Long native calls that stop on Ctrl-C. Python runs its signal handlers on the main
//! thread, between bytecodes, so a call that holds the thread in Rust would see Ctrl-C
//! only when it returns. Here the work runs on a thread of its own, watching a flag
//! (`nullspace_analysis::interrupt`), while the calling thread waits with the GIL
//! released and looks for signals every 50 ms: on one it raises the flag, waits for the
//! work to stop (at its next check) and raises the signal's exception.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{RecvTimeoutError, channel};
use std::time::Duration;

use nullspace_analysis::interrupt;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// How often the waiting thread looks for signals.
const POLL: Duration = Duration::from_millis(50);

/// `work()`, stopped by Ctrl-C (or any signal whose handler raises).
pub fn interruptible<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    interruptible_with(py, work, &mut |_| Ok(()))
}

/// [`interruptible`], calling `tick` on the calling thread (with the GIL) at every poll:
/// where a progress bar is drawn.
pub fn interruptible_with<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> T + Send,
    tick: &mut dyn FnMut(Python<'_>) -> PyResult<()>,
) -> PyResult<T> {
    let flag = Arc::new(AtomicBool::new(false));
    std::thread::scope(|s| {
        let (done, mut finished) = channel::<()>();
        let watched = Arc::clone(&flag);
        let worker = s.spawn(move || {
            let out = interrupt::watching(watched, work);
            let _ = done.send(());
            out
        });
        let join = |worker: std::thread::ScopedJoinHandle<'_, T>| {
            worker.join().map_err(|_| {
                PyRuntimeError::new_err("nullspace: the work panicked (a bug: please report it)")
            })
        };
        loop {
            // (the receiver moves in and out: it is Send, not Sync)
            let (waited, back) = py.detach(move || (finished.recv_timeout(POLL), finished));
            finished = back;
            match waited {
                // finished, or panicked (the sender dropped)
                Ok(()) | Err(RecvTimeoutError::Disconnected) => return join(worker),
                Err(RecvTimeoutError::Timeout) => {}
            }
            if let Err(signal) = py.check_signals().and_then(|()| tick(py)) {
                flag.store(true, Ordering::Relaxed);
                // the work stops at its next check; its result (Interrupted) is dropped
                // (also when the tick raised: a progress callback's error ends the call)
                let _ = py.detach(|| worker.join());
                return Err(signal);
            }
        }
    })
}
