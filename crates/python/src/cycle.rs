//! `Cycle`: a drive cycle, built in, from a trace file, or from arrays, loaded by the same
//! loader (and so the same checks and messages) as the CLI's `--cycle`.

use crate::err;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::fmt::Write as _;
use std::path::PathBuf;

/// A drive cycle on a 1 s time base.
#[pyclass(module = "hybrid_ems._core", frozen)]
#[derive(Debug, Clone)]
pub struct Cycle {
    /// The cycle.
    pub cycle: cycles::Cycle,
    /// What the `settings` of a result say about it.
    settings: serde_json::Value,
    /// The trace file it was read from (absolute), for outputs to be checked against.
    files: Vec<api::inputs::Input>,
}

impl Cycle {
    /// The trace file it was read from, if any.
    pub fn files(&self) -> &[api::inputs::Input] {
        &self.files
    }

    /// The settings of a result computed on this cycle.
    pub fn settings(&self) -> serde_json::Value {
        self.settings.clone()
    }
}

/// Little-endian f64 bytes, for `numpy.frombuffer`.
pub fn f64_bytes<'py>(py: Python<'py>, xs: &[f64]) -> Bound<'py, PyBytes> {
    let bytes: Vec<u8> = xs.iter().flat_map(|x| x.to_le_bytes()).collect();
    PyBytes::new(py, &bytes)
}

/// `name[i]` of the first value that is not finite, as an error.
fn finite(name: &str, xs: &[f64]) -> PyResult<()> {
    match xs.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(err(format!(
            "{name}[{i}]: {} is not a finite number",
            xs[i]
        ))),
    }
}

/// A JSON array of numbers, whole numbers written as integers (gears).
fn json_array(xs: &[f64]) -> String {
    let mut s = String::from("[");
    for (i, x) in xs.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        if x.fract() == 0.0 && x.abs() < 1e15 {
            let _ = write!(s, "{}", *x as i64);
        } else {
            let _ = write!(s, "{x:?}");
        }
    }
    s.push(']');
    s
}

#[pymethods]
impl Cycle {
    /// A built-in cycle (`hybrid_ems.cycles()` lists them).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        let cycle = cycles::by_name(name).map_err(|e| err(e.to_string()))?;
        Ok(Self {
            cycle,
            settings: api::settings::cycle(name),
            files: Vec::new(),
        })
    }

    /// A CSV or JSON trace file, read with the CLI's default options.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let cycle =
            cycles::load(&path, &cycles::LoadOptions::default()).map_err(|e| err(e.to_string()))?;
        let bytes = std::fs::read(&path).map_err(|e| err(format!("{}: {e}", path.display())))?;
        Ok(Self {
            cycle,
            settings: serde_json::json!({"file": path.display().to_string(), "sha256": api::settings::sha256(&bytes)}),
            files: crate::files::absolute(vec![(format!("cycle {}", path.display()), path)]),
        })
    }

    /// What the CLI's `--cycle` takes: a built-in name, else a trace file.
    #[staticmethod]
    fn load(name_or_path: &str) -> PyResult<Self> {
        let cycle = cycles::resolve(name_or_path).map_err(|e| err(e.to_string()))?;
        Ok(Self {
            cycle,
            settings: api::settings::cycle(name_or_path),
            files: crate::files::absolute(api::inputs::cycle("cycle", name_or_path)),
        })
    }

    /// A trace from JSON text: columns, rows or a serialized cycle (what `to_json` gives).
    #[staticmethod]
    #[pyo3(signature = (text, name = "dict"))]
    fn from_json(text: &str, name: &str) -> PyResult<Self> {
        let cycle = cycles::load_str(text, name, &cycles::LoadOptions::default())
            .map_err(|e| err(e.to_string()))?;
        Ok(Self {
            cycle,
            settings: serde_json::json!({"dict": name, "sha256": api::settings::sha256(text.as_bytes())}),
            files: Vec::new(),
        })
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
        finite("time_s", &time_s)?;
        finite("speed_m_s", &speed_m_s)?;
        let mut text = format!(
            "{{\"name\":{},\"time_s\":{},\"speed_m_s\":{}",
            serde_json::Value::from(name),
            json_array(&time_s),
            json_array(&speed_m_s)
        );
        for (key, col) in [("gear", &gear), ("grade", &grade)] {
            if let Some(xs) = col {
                finite(key, xs)?;
                let _ = write!(text, ",\"{key}\":{}", json_array(xs));
            }
        }
        text.push('}');
        let mut cycle = cycles::load_str(&text, name, &cycles::LoadOptions::default())
            .map_err(|e| err(e.to_string()))?;
        cycle.name = name.to_owned();
        Ok(Self {
            cycle,
            settings: serde_json::json!({"arrays": name, "sha256": api::settings::sha256(text.as_bytes())}),
            files: Vec::new(),
        })
    }

    /// The cycle serialized (speed samples, grade and gear per step, phases, soak).
    fn to_json(&self) -> PyResult<String> {
        crate::to_json(&self.cycle)
    }

    /// Speed samples at t = 0, 1, 2, ... s, as f64 bytes.
    fn speed_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        f64_bytes(py, &self.cycle.speed_m_s)
    }

    /// Grade per step, as f64 bytes (zeros where the trace gives none).
    fn grade_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let grade: Vec<f64> = self.cycle.steps().map(|s| s.grade).collect();
        f64_bytes(py, &grade)
    }

    /// Gear per step (0 = neutral), or `None` if the cycle prescribes none.
    fn gears(&self) -> Option<Vec<u8>> {
        self.cycle.gear.clone()
    }

    /// The named phases as `(name, start_step, end_step)`.
    fn phases(&self) -> Vec<(String, usize, usize)> {
        self.cycle
            .phases
            .iter()
            .map(|p| (p.name.clone(), p.start_step, p.end_step))
            .collect()
    }

    /// Duration, distance, top speed and idle share, as `cargo xtask cycles --json` lists.
    fn summary(&self) -> PyResult<String> {
        crate::to_json(&self.cycle.summary())
    }

    /// The cycle's name.
    #[getter]
    fn name(&self) -> String {
        self.cycle.name.clone()
    }

    /// Number of 1 s steps.
    #[getter]
    fn n_steps(&self) -> usize {
        self.cycle.n_steps()
    }

    /// What results say about where it came from.
    #[getter]
    fn source(&self) -> PyResult<String> {
        crate::to_json(&self.settings)
    }

    fn __repr__(&self) -> String {
        format!(
            "Cycle({}, {} s, {:.3} km)",
            self.cycle.name,
            self.cycle.n_steps(),
            self.cycle.distance_m() / 1000.0
        )
    }
}
