//! `sweep`: the design sweep of `cargo xtask sweep FILE --out DIR [--shard K/N]`, into the
//! same output directory with the same files (results.csv, results.jsonl, settings.json,
//! designs/), resumable as the CLI's; the Python side reads the tables back. The GIL is
//! released; Ctrl-C stops it between designs (the finished ones stay, a rerun resumes).

use crate::interrupt;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};

/// What a run did: `(designs, ran, resumed, rows, notes)`.
type Done = (usize, usize, usize, usize, Vec<String>);

/// Runs a sweep given as a file (`path`, against the current directory, as the CLI's
/// argument) or as JSON text (`text`, named `origin` in messages; its relative paths resolve
/// against the current directory) into `out`.
#[pyfunction]
#[pyo3(signature = (out, path = None, text = None, origin = "dict".to_owned(), shard = None))]
pub fn sweep(
    py: Python<'_>,
    out: PathBuf,
    path: Option<PathBuf>,
    text: Option<String>,
    origin: String,
    shard: Option<String>,
) -> PyResult<Done> {
    interrupt::run(py, |stop| {
        let s = match (&path, &text) {
            (Some(p), None) => ::sweep::Sweep::load(p),
            (None, Some(t)) => ::sweep::Sweep::from_json(&origin, t, Path::new("")),
            _ => return Err("give the sweep as a file or as a dict, not both".into()),
        }
        .map_err(|e| e.to_string())?;
        ::outputs::clean_journals();
        let cwd = std::env::current_dir().map_err(|e| format!("current directory: {e}"))?;
        let dir = cwd.join(&out);
        check_paths(path.as_deref(), &s, &out, &dir)?;
        let shard = match &shard {
            Some(t) => ::sweep::Shard::parse(t)?,
            None => ::sweep::Shard::ALL,
        };
        let o = ::sweep::run_until(&s, &dir, shard, &::sweep::PlainWriter, &|_, _| {}, &|| {
            stop.stopped()
        })
        .map_err(|e| e.to_string())?;
        let mut notes: Vec<String> = crate::files::notes();
        notes.extend(
            o.unusable
                .iter()
                .map(|p| format!("note: {}", ::sweep::unusable_note(p))),
        );
        Ok((o.designs, o.ran, o.resumed, o.rows, notes))
    })
}

/// Refuses, before anything runs, an `out` that holds the sweep file or a file it names (as
/// the CLI does, `--out` in messages naming the same rule).
fn check_paths(
    file: Option<&Path>,
    s: &::sweep::Sweep,
    out: &Path,
    dir: &Path,
) -> Result<(), String> {
    ::outputs::resolve_dir(out, "out=").map_err(|e| e.to_string())?;
    let mut paths = ::outputs::RunPaths::new();
    let origin = file.map_or_else(|| "the sweep dict".to_string(), |f| f.display().to_string());
    if let Some(f) = file {
        paths.input(format!("the sweep file {}", f.display()), f);
    }
    for (field, path) in &s.inputs {
        paths.input(format!("`{field}` of {origin} ({})", path.display()), path);
    }
    paths.output_dir_additive(format!("out={}", out.display()), dir);
    paths.check().map_err(|e| e.to_string())
}
