//! `Cycle`: a drive cycle, built in, from a trace file, or from arrays, loaded by the same
//! loader (and so the same checks and messages) as the CLI's `--cycle`.

use crate::err;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::PathBuf;

/// A drive cycle on a 1 s time base.
#[pyclass(module = "hybrid_ems._core", frozen)]
#[derive(Debug, Clone)]
pub struct Cycle(hybrid_ems::Cycle);

impl Cycle {
    /// The loaded cycle.
    pub fn get(&self) -> &hybrid_ems::Cycle {
        &self.0
    }

    /// The trace file it was read from, if any (absolute).
    pub fn files(&self) -> Vec<hybrid_ems::Input> {
        self.0.inputs("cycle")
    }

    /// The trace.
    fn trace(&self) -> &hybrid_ems::Trace {
        self.0.trace()
    }
}

/// Little-endian f64 bytes, for `numpy.frombuffer`.
pub fn f64_bytes<'py>(py: Python<'py>, xs: &[f64]) -> Bound<'py, PyBytes> {
    let bytes: Vec<u8> = xs.iter().flat_map(|x| x.to_le_bytes()).collect();
    PyBytes::new(py, &bytes)
}

fn made(c: hybrid_ems::Result<hybrid_ems::Cycle>) -> PyResult<Cycle> {
    c.map(Cycle).map_err(|e| err(e.to_string()))
}

#[pymethods]
impl Cycle {
    /// A built-in cycle (`hybrid_ems.cycles()` lists them).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        made(hybrid_ems::Cycle::builtin(name))
    }

    /// A CSV or JSON trace file, read with the CLI's default options.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        made(hybrid_ems::Cycle::from_file(&path))
    }

    /// What the CLI's `--cycle` takes: a built-in name, else a trace file.
    #[staticmethod]
    fn load(name_or_path: &str) -> PyResult<Self> {
        made(hybrid_ems::Cycle::load(name_or_path))
    }

    /// A trace from JSON text: columns, rows or a serialized cycle (what `to_json` gives).
    #[staticmethod]
    #[pyo3(signature = (text, name = "dict"))]
    fn from_json(text: &str, name: &str) -> PyResult<Self> {
        made(hybrid_ems::Cycle::from_json(text, name))
    }

    /// A trace from samples: time (s), speed (m/s), optionally a gear and a grade per sample;
    /// resampled to whole seconds and checked as a trace file is.
    #[staticmethod]
    #[pyo3(signature = (time_s, speed_m_s, gear = None, grade = None, name = "arrays"))]
    fn from_arrays(
        time_s: Vec<f64>,
        speed_m_s: Vec<f64>,
        gear: Option<Vec<f64>>,
        grade: Option<Vec<f64>>,
        name: &str,
    ) -> PyResult<Self> {
        made(hybrid_ems::Cycle::from_arrays(
            &time_s,
            &speed_m_s,
            gear.as_deref(),
            grade.as_deref(),
            name,
        ))
    }

    /// The cycle serialized (speed samples, grade and gear per step, phases, soak).
    fn to_json(&self) -> PyResult<String> {
        crate::to_json(self.trace())
    }

    /// Speed samples at t = 0, 1, 2, ... s, as f64 bytes.
    fn speed_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        f64_bytes(py, &self.trace().speed_m_s)
    }

    /// Grade per step, as f64 bytes (zeros where the trace gives none).
    fn grade_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let grade: Vec<f64> = self.trace().steps().map(|s| s.grade).collect();
        f64_bytes(py, &grade)
    }

    /// Gear per step (0 = neutral), or `None` if the cycle prescribes none.
    fn gears(&self) -> Option<Vec<u8>> {
        self.trace().gear.clone()
    }

    /// The named phases as `(name, start_step, end_step)`.
    fn phases(&self) -> Vec<(String, usize, usize)> {
        self.trace()
            .phases
            .iter()
            .map(|p| (p.name.clone(), p.start_step, p.end_step))
            .collect()
    }

    /// Duration, distance, top speed and idle share, as `cargo xtask cycles --json` lists.
    fn summary(&self) -> PyResult<String> {
        crate::to_json(&self.trace().summary())
    }

    /// The cycle's name.
    #[getter]
    fn name(&self) -> String {
        self.trace().name.clone()
    }

    /// Number of 1 s steps.
    #[getter]
    fn n_steps(&self) -> usize {
        self.trace().n_steps()
    }

    /// What results say about where it came from.
    #[getter]
    fn source(&self) -> PyResult<String> {
        crate::to_json(self.0.source())
    }

    fn __repr__(&self) -> String {
        format!(
            "Cycle({}, {} s, {:.3} km)",
            self.trace().name,
            self.trace().n_steps(),
            self.trace().distance_m() / 1000.0
        )
    }
}
