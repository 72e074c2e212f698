//! Ctrl-C during long work: the work runs on a thread of its own while the calling Python thread
//! (where signals arrive) waits for it with the GIL released, checking for signals now and then.
//! On an interrupt it sets the work's cancel flag, waits for the work to stop and raises
//! `KeyboardInterrupt`.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pyo3::prelude::*;

use crate::errors::value_error;

/// How often the waiting thread checks for signals.
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// Runs `work`, which stops soon after `cancel` is set, so that Ctrl-C interrupts it.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    cancel: &AtomicBool,
    work: impl FnOnce() -> PyResult<T> + Send,
) -> PyResult<T> {
    py.detach(|| {
        std::thread::scope(|s| {
            let caller = std::thread::current();
            let h = s.spawn(move || {
                let r = work();
                caller.unpark();
                r
            });
            while !h.is_finished() {
                std::thread::park_timeout(SIGNAL_POLL);
                if h.is_finished() {
                    break;
                }
                if let Err(e) = Python::attach(|py| py.check_signals()) {
                    cancel.store(true, Ordering::Relaxed);
                    let _ = h.join();
                    return Err(e);
                }
            }
            h.join()
                .map_err(|_| value_error("the computation stopped on an internal error"))?
        })
    })
}
