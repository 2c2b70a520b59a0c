//! `Vehicle`: a vehicle as `hybrid_ems` loads it (a snapshot of the JSON text it was read
//! from: a file changed later does not change the object), checked whole when made.

use crate::err;
use pyo3::prelude::*;
use std::path::PathBuf;

/// A vehicle: a preset, a JSON file or a dict.
#[pyclass(module = "hybrid_ems._core", frozen)]
#[derive(Debug, Clone)]
pub struct Vehicle(hybrid_ems::Vehicle);

impl Vehicle {
    /// The loaded vehicle.
    pub fn get(&self) -> &hybrid_ems::Vehicle {
        &self.0
    }

    /// Its plausibility warnings as the CLI prints them (`FILE: PATH: why`).
    pub fn warning_lines(&self) -> Vec<String> {
        self.0.warnings().iter().map(ToString::to_string).collect()
    }

    /// The files it was read from (absolute): the vehicle file and the part files it names.
    pub fn files(&self) -> Vec<hybrid_ems::Input> {
        self.0.inputs("vehicle")
    }
}

fn made(v: hybrid_ems::Result<hybrid_ems::Vehicle>) -> PyResult<Vehicle> {
    v.map(Vehicle).map_err(|e| err(e.to_string()))
}

#[pymethods]
impl Vehicle {
    /// A preset by name (`hybrid_ems.presets()` lists them).
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        made(hybrid_ems::Vehicle::preset(name))
    }

    /// What the CLI's `--vehicle` takes: a preset name, else a file path.
    #[staticmethod]
    fn load(name_or_path: &str) -> PyResult<Self> {
        made(hybrid_ems::Vehicle::load(name_or_path))
    }

    /// A vehicle JSON file (relative paths against the current directory; part files it
    /// names against its own directory), or a FASTSim 3.1 vehicle file (`.yaml`/`.yml`),
    /// imported as `cargo xtask import fastsim` does.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        made(hybrid_ems::Vehicle::from_file(&path))
    }

    /// A vehicle from JSON text (the Python side passes `json.dumps` of a dict); `name` labels
    /// it in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "dict"))]
    fn from_json(text: String, name: &str) -> PyResult<Self> {
        made(hybrid_ems::Vehicle::from_json(&text, name))
    }

    /// The vehicle as the JSON a file would hold (part references resolved).
    fn to_json(&self) -> PyResult<String> {
        self.0.to_json().map_err(|e| err(e.to_string()))
    }

    /// The plausibility warnings (the vehicle is valid, or it could not have been made).
    fn warnings(&self) -> Vec<String> {
        self.warning_lines()
    }

    /// The display name.
    #[getter]
    fn name(&self) -> String {
        self.0.name().to_owned()
    }

    /// Whether it has a battery and a motor.
    #[getter]
    fn is_hybrid(&self) -> bool {
        self.0.is_hybrid()
    }

    /// What results say about where it came from.
    #[getter]
    fn source(&self) -> PyResult<String> {
        crate::to_json(self.0.source())
    }

    fn __repr__(&self) -> String {
        format!("Vehicle({})", self.origin())
    }
}

impl Vehicle {
    /// How the repr names it (`preset civic_ima_mt`, the path as given, the dict's name).
    fn origin(&self) -> String {
        match self.0.source().get("preset").and_then(|p| p.as_str()) {
            Some(p) => format!("preset {p}"),
            None => self.0.given().to_owned(),
        }
    }
}
