//! The per-step CSV (the bytes `--trajectory` writes) as columns: numbers as f64 bytes for
//! `numpy.frombuffer` (an empty cell NaN), the text columns (modes, clutch state, fallbacks)
//! as lists of strings.

use crate::err;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyList};

/// The columns that hold words, not numbers.
const TEXT: [&str; 4] = ["clutch", "mode", "intended_mode", "fallback"];

/// `[(name, bytes | list[str]), ...]` in the CSV's column order.
#[pyfunction]
pub fn columns<'py>(py: Python<'py>, csv: &[u8]) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
    let text = std::str::from_utf8(csv).map_err(|e| err(format!("trajectory: {e}")))?;
    let mut lines = text.lines();
    let names: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let mut cols: Vec<Vec<&str>> = vec![Vec::new(); names.len()];
    for (k, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != names.len() {
            return Err(err(format!(
                "trajectory: row {k} has {} cells, the header {}",
                cells.len(),
                names.len()
            )));
        }
        for (col, cell) in cols.iter_mut().zip(cells) {
            col.push(cell);
        }
    }
    names
        .iter()
        .zip(cols)
        .map(|(name, col)| {
            let value = if TEXT.contains(name) {
                PyList::new(py, col)?.into_any()
            } else {
                let mut bytes = Vec::with_capacity(8 * col.len());
                for cell in col {
                    // An empty cell is a value the run does not have (the SOC of a car
                    // without battery): NaN in numpy, as pandas reads it.
                    let x: f64 = if cell.is_empty() {
                        f64::NAN
                    } else {
                        cell.parse().map_err(|_| {
                            err(format!("trajectory: {name}: `{cell}` is no number"))
                        })?
                    };
                    bytes.extend_from_slice(&x.to_le_bytes());
                }
                PyBytes::new(py, &bytes).into_any()
            };
            Ok(((*name).to_owned(), value))
        })
        .collect()
}
