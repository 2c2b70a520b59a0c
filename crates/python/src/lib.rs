//! `hybrid_ems._core`: the native half of the Python package `hybrid_ems` (the other half,
//! `python/hybrid_ems/__init__.py`, turns what this returns into numpy arrays and result
//! objects). It runs what `cargo xtask` runs, through the same library (`hybrid_ems`), so the
//! results and the error messages are the CLI's; results cross as JSON text and the per-step
//! CSV bytes of `--trajectory`. It depends on the project's crates only through `hybrid_ems`
//! (and `outputs`, the file-writing rules, and `study`, the thesis study).

mod accel;
mod columns;
mod cycle;
mod files;
mod interrupt;
mod run;
mod study_run;
mod sweep;
mod vehicle;

use pyo3::prelude::*;

pyo3::create_exception!(
    _core,
    HybridEmsError,
    pyo3::exceptions::PyValueError,
    "An input or an option the CLI would refuse; the message is the CLI's."
);

/// A message of the shared layer as the package's exception.
pub(crate) fn err(message: impl Into<String>) -> PyErr {
    HybridEmsError::new_err(message.into())
}

/// JSON text of a value the library serialized (never fails for our types; an error would be
/// a bug, reported rather than panicking).
pub(crate) fn to_json(v: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| err(format!("internal error: {e}")))
}

/// What made a result computed from Python.
pub(crate) fn program() -> hybrid_ems::Program {
    hybrid_ems::Program::named("hybrid-ems python")
}

/// Every registered kind as JSON: `[{tag, role, summary}, ...]`, as `cargo xtask kinds --json`.
#[pyfunction]
fn kinds() -> PyResult<String> {
    to_json(&hybrid_ems::kinds())
}

/// The JSON Schema of one kind (or `vehicle`, `body`), as `cargo xtask kinds --schema KIND --json`.
#[pyfunction]
fn schema(kind: &str) -> PyResult<String> {
    match hybrid_ems::schema(kind).map_err(|e| err(e.to_string()))? {
        hybrid_ems::SchemaLookup::Unregistered { kind: k, .. } => Err(err(format!(
            "{} `{}`: no field table registered",
            k.role, k.tag
        ))),
        found => to_json(&found.json().unwrap_or_default()),
    }
}

/// The preset vehicle names.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    hybrid_ems::presets()
}

/// The built-in cycles' summaries as JSON, as `cargo xtask cycles --json`.
#[pyfunction]
fn cycles_json() -> PyResult<String> {
    to_json(&hybrid_ems::cycles().map_err(|e| err(e.to_string()))?)
}

/// The built-in controller names `simulate` takes.
#[pyfunction]
fn controller_names() -> Vec<&'static str> {
    hybrid_ems::controllers()
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("HybridEmsError", m.py().get_type::<HybridEmsError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<vehicle::Vehicle>()?;
    m.add_class::<cycle::Cycle>()?;
    m.add_function(wrap_pyfunction!(kinds, m)?)?;
    m.add_function(wrap_pyfunction!(schema, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(cycles_json, m)?)?;
    m.add_function(wrap_pyfunction!(controller_names, m)?)?;
    m.add_function(wrap_pyfunction!(columns::columns, m)?)?;
    m.add_function(wrap_pyfunction!(run::optimize, m)?)?;
    m.add_function(wrap_pyfunction!(run::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run::derive, m)?)?;
    m.add_function(wrap_pyfunction!(accel::accelerate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(study_run::study, m)?)?;
    m.add_function(wrap_pyfunction!(files::check_outputs, m)?)?;
    m.add_function(wrap_pyfunction!(files::write_files, m)?)?;
    Ok(())
}
