//! `study`: the thesis study of `cargo xtask study --out DIR [--only IDS] [--quick] [--fine]
//! [--force]`, into the same output directory with the same files (REPORT.md, summary.json,
//! figures/, csv/), through the same library (`study::run`). The GIL is released while it
//! runs; the study has no point to stop at, so Ctrl-C takes effect when it has written its
//! output (the KeyboardInterrupt follows).

use crate::interrupt;
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Mutex;

/// Runs the study into `out` (against the current directory, as the CLI's `--out`) and
/// returns `(outcome JSON, warnings)`: the outcome `{out, ran, kept, total_seconds, failed,
/// rows, table}`, the warnings the vehicles loaded raised and the notes on cleaned leftovers.
#[pyfunction]
#[pyo3(signature = (out, only = None, quick = false, fine = false, force = false))]
pub fn study(
    py: Python<'_>,
    out: PathBuf,
    only: Option<String>,
    quick: bool,
    fine: bool,
    force: bool,
) -> PyResult<(String, Vec<String>)> {
    let root = ::study::repository();
    if !root.join("studies").is_dir() {
        return Err(crate::err(format!(
            "the study reads the repository it was built from ({}), which is not there: \
             install the package from a clone (`pip install ./crates/python`) and keep the clone",
            root.display()
        )));
    }
    let request = ::study::StudyRequest {
        out: Some(out.clone()),
        force,
        only: only.clone(),
        quick,
        fine,
        caller: ::study::Caller {
            program: crate::program().record(),
            command: call(&out, only.as_deref(), quick, fine, force),
            spelling: ::study::Spelling {
                out: "out=",
                force: "force=True",
                only: "only=",
            },
        },
    };
    interrupt::run(py, move |_stop| {
        ::outputs::clean_journals();
        let warnings = Mutex::new(Vec::new());
        let heard = |e: ::study::Event<'_>| {
            if let ::study::Event::Warning(w) = e {
                if let Ok(mut list) = warnings.lock() {
                    list.push(w.to_owned());
                }
            }
        };
        let outcome = ::study::run(&request, &heard).map_err(|e| e.to_string())?;
        let mut said = warnings.into_inner().unwrap_or_default();
        said.extend(crate::files::notes());
        let failed: Vec<serde_json::Value> = outcome
            .failed
            .iter()
            .map(|(id, why)| serde_json::json!({"id": id, "error": why}))
            .collect();
        let doc = serde_json::json!({
            "out": outcome.out,
            "ran": outcome.ran,
            "kept": outcome.kept,
            "total_seconds": outcome.total_seconds,
            "failed": failed,
            "failure": outcome.failure(),
            "rows": outcome.rows,
            "table": outcome.table(),
        });
        Ok((doc.to_string(), said))
    })
}

/// The call that reproduces a run, for the report and the manifest.
fn call(out: &std::path::Path, only: Option<&str>, quick: bool, fine: bool, force: bool) -> String {
    let mut args = vec![format!("out={:?}", out.display().to_string())];
    if let Some(ids) = only {
        args.push(format!("only={ids:?}"));
    }
    for (on, name) in [(quick, "quick"), (fine, "fine"), (force, "force")] {
        if on {
            args.push(format!("{name}=True"));
        }
    }
    format!("hybrid_ems.study({})", args.join(", "))
}
