//! Rust work with the GIL released, interruptible by Ctrl-C.
//!
//! The CLI lets Ctrl-C end the process (`xtask/src/temps.rs`); a notebook must survive it
//! instead. Python runs signal handlers only on its main thread, and only when that thread
//! asks, so the work runs on a worker thread while the calling (main) thread, GIL released,
//! waits for it and every [`POLL`] takes the GIL for a moment to run the handlers
//! (`PyErr_CheckSignals`). When one raises (KeyboardInterrupt), it sets the flag of the
//! `hybrid_ems::Context` the work runs in ([`Stop::context`]): the DP solver leaves after its
//! current step (every buffer dropped on the way), a sweep stops before its next design, and
//! the caller gets the KeyboardInterrupt. Work without such a point (building the cost matrix,
//! a forward simulation, PMP's shooting) runs to its end first.

use crate::err;
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::sync::Arc;
use std::time::Duration;

/// How often the waiting thread looks for a signal.
const POLL: Duration = Duration::from_millis(50);

/// The flag the work reads: through [`Stop::context`] for `hybrid_ems`'s jobs (the DP
/// leaves after its current step, a sweep stops before its next design).
#[derive(Debug)]
pub struct Stop(Arc<AtomicBool>);

impl Stop {
    /// The context `hybrid_ems`'s jobs run in: results name the Python package, Ctrl-C
    /// cancels.
    pub fn context(&self) -> hybrid_ems::Context<'static> {
        hybrid_ems::Context::new(crate::program()).with_cancel(Arc::clone(&self.0))
    }
}

/// Runs `work` on a worker thread with the GIL released; Ctrl-C stops it (see the module
/// doc). A panic in `work` (a bug) becomes an exception, never a crash.
pub fn run<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&Stop) -> Result<T, String> + Send,
) -> PyResult<T> {
    let stop = Stop(Arc::new(AtomicBool::new(false)));
    let (done_tx, done_rx) = channel::<()>();
    let (outcome, signal) = py.detach(move || {
        std::thread::scope(|s| {
            let worker = s.spawn(|| {
                let r = catch_unwind(AssertUnwindSafe(|| work(&stop)));
                let _ = done_tx.send(());
                r
            });
            let mut signal: Option<PyErr> = None;
            loop {
                match done_rx.recv_timeout(POLL) {
                    Ok(()) | Err(RecvTimeoutError::Disconnected) => break,
                    Err(RecvTimeoutError::Timeout) if signal.is_none() => {
                        if let Err(e) = Python::attach(|py| py.check_signals()) {
                            signal = Some(e);
                            stop.0.store(true, Ordering::Relaxed);
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                }
            }
            (worker.join(), signal)
        })
    });
    if let Some(e) = signal {
        return Err(e);
    }
    match outcome {
        Ok(Ok(result)) => result.map_err(err),
        Ok(Err(payload)) | Err(payload) => Err(err(format!(
            "internal error (a bug, please report it): {}",
            panic_message(payload.as_ref())
        ))),
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic".to_owned()
    }
}
