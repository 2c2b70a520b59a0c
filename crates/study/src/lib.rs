//! The Civic IMA thesis study as a library: every experiment of the thesis (SPEC §4) and of
//! its Appendix F paper run on this project's models, compared with the published numbers,
//! with figures, per-step CSVs, `REPORT.md` and `summary.json`.
//!
//! [`run`] runs the experiments a [`StudyRequest`] names (in parallel) and writes the output
//! directory through the `outputs` crate's rules: built beside the target and swapped in
//! whole, replacing only an empty folder or a study's own earlier output. It prints nothing:
//! progress and warnings reach the caller as [`Event`]s, the result is a [`StudyOutcome`]
//! (its rows, the summary table, the experiments that failed). `cargo xtask study` is its
//! front end (the Python package's `hybrid_ems.study` is to be the second). What each
//! experiment runs and the published numbers it is compared with are data,
//! `studies/thesis/<id>.json`, embedded at build time.
//!
//! ```no_run
//! let request = study::StudyRequest {
//!     out: Some("my-study".into()),
//!     force: false,
//!     only: Some("5.5".into()),
//!     quick: true,
//!     fine: false,
//!     caller: study::Caller {
//!         program: serde_json::json!({"name": "my tool", "version": "1"}),
//!         command: "my tool, 5.5 quick".into(),
//!         spelling: study::Spelling { out: "out", force: "force", only: "only" },
//!     },
//! };
//! let outcome = study::run(&request, &|_| {}).expect("the output was written");
//! println!("{}", outcome.table());
//! ```

mod bars;
mod colour_map;
mod contour;
mod experiments;
mod figures;
mod moves;
mod outdir;
mod plots;
mod report;
mod request;
mod row;
mod run;
mod saved;
mod settings;
mod targets;
mod thesis;
mod tornado;

pub use experiments::list as experiments;
pub use outdir::repository;
pub use plots::power_figure;
pub use request::{Caller, Error, Event, Spelling, StudyOutcome, StudyRequest};
pub use row::Row;
pub use run::run;
