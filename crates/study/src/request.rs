//! What a front end asks of the study, what it hears while the study runs, and what it gets
//! back: the study itself prints nothing.

use crate::row::Row;
use std::path::{Path, PathBuf};

/// One run of the study, as `cargo xtask study` and `hybrid_ems.study(...)` take it.
#[derive(Debug, Clone)]
pub struct StudyRequest {
    /// Output directory, against the current directory; `None`: the repository's
    /// `target/study`. Replaced at the end of a run only if it is empty, missing, or a
    /// study's own output (or with [`force`](Self::force)); with [`only`](Self::only) the
    /// sections it does not rerun are kept from it.
    pub out: Option<PathBuf>,
    /// Replace `out` even if it holds files the study did not write (they are deleted).
    pub force: bool,
    /// Comma-separated experiment ids to run (`5.5,6.2`; a chapter letter such as `F` names
    /// all of its experiments); `None`: all.
    pub only: Option<String>,
    /// A reduced study: coarse grid (1000 J), NEDC only.
    pub quick: bool,
    /// Add the 10 J grid to the grid-convergence series and the finer settings of the
    /// experiments that have them.
    pub fine: bool,
    /// Who runs it: what the outputs say made them, and how messages name the options.
    pub caller: Caller,
}

/// The front end that runs the study.
#[derive(Debug, Clone)]
pub struct Caller {
    /// `settings.program` of `summary.json`: what made the output (`{"name", "version"}`).
    pub program: serde_json::Value,
    /// The call that reproduces this run, for the report and the manifest
    /// (`cargo xtask study --quick`); a kept section whose call differs says so.
    pub command: String,
    /// How messages name the options.
    pub spelling: Spelling,
}

/// The names of the study's options in a front end's messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Spelling {
    /// The output directory (`--out`; Python's `out=`).
    pub out: &'static str,
    /// Replacing a folder the study did not write (`--force`).
    pub force: &'static str,
    /// The experiments to run (`--only`).
    pub only: &'static str,
}

/// Something a front end may show while the study runs (a spinner, a line, a warning).
/// The callback is called from the threads the experiments run on.
#[derive(Debug, Clone, Copy)]
pub enum Event<'a> {
    /// `out` is about to be replaced whole under `force`, files the study did not write
    /// included (before any experiment runs).
    Replacing {
        /// The output directory.
        out: &'a Path,
    },
    /// An experiment started.
    Started {
        /// Its id (`5.5`).
        id: &'a str,
        /// Its title.
        title: &'a str,
    },
    /// An experiment ended.
    Finished {
        /// Its id.
        id: &'a str,
        /// Its title.
        title: &'a str,
        /// Whether it gave its section (else the report says why it failed).
        ok: bool,
        /// Wall-clock seconds it took.
        seconds: f64,
    },
    /// A plausibility warning on a vehicle an experiment loaded, as the CLI prints it after
    /// `warning: ` (`FILE: PATH: why`); it never stops a run.
    Warning(&'a str),
}

/// What a finished run wrote and found. Experiments that failed are listed in
/// [`failed`](Self::failed): the output is written all the same, their sections saying why.
#[derive(Debug, Clone)]
pub struct StudyOutcome {
    /// The output directory (absolute); the report is `REPORT.md` in it.
    pub out: PathBuf,
    /// The rows of `summary.json`, in report order (wall-clock times are in `timings.json`).
    pub rows: Vec<Row>,
    /// Experiments run by this call.
    pub ran: usize,
    /// Sections kept from the earlier output (with `only`).
    pub kept: usize,
    /// Wall-clock seconds of the experiments.
    pub total_seconds: f64,
    /// Experiments that failed: (id, why).
    pub failed: Vec<(String, String)>,
}

impl StudyOutcome {
    /// The summary table the CLI prints at the end of a run.
    pub fn table(&self) -> String {
        let rows: Vec<&Row> = self.rows.iter().collect();
        crate::report::summary_table(&rows)
    }

    /// The error a front end reports when some experiment failed, `None` when none did.
    pub fn failure(&self) -> Option<String> {
        (!self.failed.is_empty()).then(|| {
            let lines: Vec<String> = self
                .failed
                .iter()
                .map(|(id, e)| format!("{id}: {e}"))
                .collect();
            format!(
                "{} experiment(s) failed (see the report):\n  {}",
                self.failed.len(),
                lines.join("\n  ")
            )
        })
    }
}

/// Why the study could not run or write its output (an experiment's own failure is not an
/// error: see [`StudyOutcome::failed`]). Display is the message the CLI prints after
/// `error: `.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Error {
    /// `only` names no experiment, or one the study does not have.
    #[error("{0}")]
    Selection(String),
    /// The output directory cannot be used (it holds an input, is not the study's to
    /// replace, has an unreadable manifest) or writing it failed.
    #[error("{0}")]
    Output(String),
    /// The study's own data (`studies/thesis/*.json`) does not read.
    #[error("{0}")]
    Data(String),
}
