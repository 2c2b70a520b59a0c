//! Files the package writes (`optimize(export_cost_matrix=...)`, `Controller.save`), by the
//! CLI's rules (`outputs`): checked against the files the run read before it runs, then
//! written atomically (through symlinks, into FIFOs); what killed runs left is cleaned first.

use crate::cycle::Cycle;
use crate::err;
use crate::vehicle::Vehicle;
use pyo3::prelude::*;
use std::path::PathBuf;

/// `files` with their paths made absolute (against the current directory now, as the CLI
/// resolves them; a later `os.chdir` does not move them).
pub fn absolute(files: Vec<api::inputs::Input>) -> Vec<api::inputs::Input> {
    files
        .into_iter()
        .map(|(shown, p)| (shown, std::path::absolute(&p).unwrap_or(p)))
        .collect()
}

/// Refuses an output that lands on a file `vehicle` or `cycle` was read from, or on another
/// output; `outputs` are `(how messages name it, path)`, e.g. `("export_cost_matrix=", p)`.
#[pyfunction]
pub fn check_outputs(
    vehicle: &Vehicle,
    cycle: &Cycle,
    outputs: Vec<(String, PathBuf)>,
) -> PyResult<()> {
    let mut paths = ::outputs::RunPaths::new();
    for (shown, path) in vehicle.files().iter().chain(cycle.files()) {
        paths.input(shown.clone(), path);
    }
    for (name, path) in &outputs {
        paths.output(format!("{name}{}", path.display()), path);
    }
    paths.check().map_err(|e| err(e.to_string()))
}

/// Writes every `(path, bytes)` together, atomically; returns the notes of what killed runs
/// left and was cleaned (the Python side warns with them). The GIL is released: writing into
/// a FIFO waits for its reader, which may be a Python thread.
#[pyfunction]
pub fn write_files(py: Python<'_>, files: Vec<(PathBuf, Vec<u8>)>) -> PyResult<Vec<String>> {
    py.detach(|| {
        ::outputs::clean_journals();
        let refs: Vec<(&std::path::Path, &[u8])> = files
            .iter()
            .map(|(p, b)| (p.as_path(), b.as_slice()))
            .collect();
        ::outputs::write_files(&refs).map_err(|e| e.to_string())
    })
    .map_err(err)?;
    Ok(notes())
}

/// The queued notes of cleaned leftovers, as warnings' text.
pub fn notes() -> Vec<String> {
    ::outputs::take_notes()
        .into_iter()
        .map(|n| format!("note: {n}"))
        .collect()
}
