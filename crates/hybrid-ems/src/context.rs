//! How a job runs: the program its results name in their settings, a flag that cancels it,
//! and where its progress goes. A "run" is a result everywhere in this project (a DP run, a
//! rule run), so the thing a job runs *in* is a [`Context`].

use crate::{Error, Result};
use serde_json::{json, Value};
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// What computed a result: the `program` of every result's `settings`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Program {
    /// Its name (`hybrid-ems xtask`, `hybrid-ems python`).
    pub name: String,
    /// Its version.
    pub version: String,
}

impl Program {
    /// A program of this workspace's version, named `name`.
    pub fn named(name: &str) -> Self {
        Self {
            name: name.to_owned(),
            version: env!("CARGO_PKG_VERSION").to_owned(),
        }
    }

    /// The record in a result's settings: `{"name": ..., "version": ...}`.
    pub fn record(&self) -> Value {
        json!({"name": self.name, "version": self.version})
    }
}

impl Default for Program {
    /// `hybrid-ems`, this library called from Rust.
    fn default() -> Self {
        Self::named("hybrid-ems")
    }
}

/// A progress callback: `(done, total)` in the job's own unit (DP steps, sweep designs).
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// How a job runs. `Context::default()` is a Rust caller's: program `hybrid-ems`, never
/// cancelled, no progress.
///
/// Cancellation: set the flag given to [`Context::with_cancel`] (the Python package does on
/// Ctrl-C) and the DP stops after its current step, a sweep before its next design, with
/// [`Error::Interrupted`]; building a cost matrix, a forward simulation and PMP's shooting
/// run to their end first.
#[derive(Clone, Default)]
pub struct Context<'a> {
    program: Program,
    cancel: Option<Arc<AtomicBool>>,
    progress: Option<Progress<'a>>,
}

impl std::fmt::Debug for Context<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Context")
            .field("program", &self.program)
            .field("cancelled", &self.cancelled())
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

/// The unwinding payload of a cancelled DP solve.
struct Cancelled;

impl<'a> Context<'a> {
    /// A context whose results name `program`.
    pub fn new(program: Program) -> Self {
        Self {
            program,
            ..Self::default()
        }
    }

    /// The same, cancelled when `flag` is set.
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// The same, reporting progress to `progress`.
    pub fn with_progress(mut self, progress: Progress<'a>) -> Self {
        self.progress = Some(progress);
        self
    }

    /// The program results name.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// Whether the job is to stop.
    pub fn cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// Reports progress, if anyone listens.
    pub(crate) fn report(&self, done: usize, total: usize) {
        if let Some(p) = self.progress {
            p(done, total);
        }
    }

    /// Runs a DP solve, giving it a step hook (`None` when no one listens or cancels, so the
    /// solver takes its plain path) that reports `(steps done, total)` and leaves the solve
    /// at once when the job is cancelled: the hook unwinds out of the solver (every buffer is
    /// dropped on the way; [`resume_unwind`] runs no panic hook, so nothing is printed) and
    /// the unwinding is caught here as [`Error::Interrupted`]. Any other panic goes on.
    pub(crate) fn solve<T>(
        &self,
        total: usize,
        work: impl FnOnce(Option<&(dyn Fn(usize) + Sync)>) -> Result<T>,
    ) -> Result<T> {
        if self.cancel.is_none() && self.progress.is_none() {
            return work(None);
        }
        let hook = |k: usize| {
            self.report(k, total);
            if self.cancelled() {
                resume_unwind(Box::new(Cancelled));
            }
        };
        match catch_unwind(AssertUnwindSafe(|| work(Some(&hook)))) {
            Ok(r) => r,
            Err(payload) if payload.is::<Cancelled>() => Err(Error::interrupted()),
            Err(payload) => resume_unwind(payload),
        }
    }
}
