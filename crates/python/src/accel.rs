//! `accelerate`: the full-throttle run of `cargo xtask accelerate` through the shared layer,
//! with the GIL released: its JSON (what `--json` prints), its per-step CSV (what `--out`
//! writes as `csv/accelerate.csv`) and the warnings the CLI prints on stderr.

use crate::interrupt;
use crate::vehicle::Vehicle;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

/// A full-throttle run from standstill, options as `cargo xtask accelerate`.
#[pyfunction]
#[pyo3(signature = (vehicle, dt_s = 0.1, top_speed_m_s = 45.0))]
pub fn accelerate<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, Vehicle>,
    dt_s: f64,
    top_speed_m_s: f64,
) -> PyResult<(String, Bound<'py, PyBytes>, Vec<String>)> {
    let v = vehicle.get();
    let (json, csv, warnings) = interrupt::run(py, |_| {
        let (car, warnings) = v.assemble()?;
        let s = api::accelerate::options(dt_s, top_speed_m_s);
        let run = api::accelerate::run(&car, v.given(), &s)?;
        let json = api::accelerate::json(&run, &s, v.settings(), crate::program())?;
        let csv = run.csv().map_err(|e| e.to_string())?;
        Ok((json, csv, warnings))
    })?;
    Ok((crate::to_json(&json)?, PyBytes::new(py, &csv), warnings))
}
