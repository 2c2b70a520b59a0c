//! `Vehicle`: a vehicle file's text as it was read (a snapshot: a file changed later does not
//! change the object), checked whole when made, assembled again for every run as the CLI does.

use crate::err;
use drivetrain::{Powertrain, VehicleFile};
use pyo3::prelude::*;
use std::path::PathBuf;

/// A vehicle: a preset, a JSON file or a dict.
#[pyclass(module = "hybrid_ems._core", frozen)]
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// The JSON text.
    text: String,
    /// How messages name it (`preset civic_ima_mt`, the path as given, `dict`).
    origin: String,
    /// Where part files it names are resolved (a file's directory).
    dir: Option<PathBuf>,
    /// What the `settings` of a result say about it.
    settings: serde_json::Value,
    /// The name warnings and assembly errors put first (the CLI's: the argument as given).
    given: String,
    /// The files it was read from (absolute): the vehicle file and the part files it names.
    files: Vec<api::inputs::Input>,
}

impl Vehicle {
    /// The parsed file, checked.
    fn file(&self) -> Result<VehicleFile, String> {
        VehicleFile::from_json_in(&self.origin, &self.text, self.dir.as_deref())
            .map_err(|e| e.to_string())
    }

    /// The car, assembled, with its plausibility warnings (`FILE: PATH: why`).
    pub fn assemble(&self) -> Result<(Powertrain, Vec<String>), String> {
        let (car, warnings) = api::assemble(self.file()?, &self.given)?;
        let lines = warnings
            .iter()
            .map(|w| format!("{}: {w}", self.given))
            .collect();
        Ok((car, lines))
    }

    /// The files it was read from, if any.
    pub fn files(&self) -> &[api::inputs::Input] {
        &self.files
    }

    /// How errors name it (the CLI's: the argument as given).
    pub fn given(&self) -> &str {
        &self.given
    }

    /// The settings of a result computed with this vehicle.
    pub fn settings(&self) -> serde_json::Value {
        self.settings.clone()
    }

    /// Checks the text at once: an object that exists can be run.
    fn checked(self) -> PyResult<Self> {
        self.assemble().map_err(err)?;
        Ok(self)
    }
}

/// The preset names.
fn presets() -> Vec<&'static str> {
    drivetrain::PRESETS.iter().map(|(n, _)| *n).collect()
}

#[pymethods]
impl Vehicle {
    /// A preset by name (`hybrid_ems.presets()` lists them).
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        let Some((n, text)) = drivetrain::PRESETS.iter().find(|(n, _)| *n == name) else {
            // The CLI's message for a name that is neither preset nor file.
            return Err(err(drivetrain::LoadError::NotFound {
                name: name.to_owned(),
                presets: presets().join(", "),
            }
            .to_string()));
        };
        Self {
            text: (*text).to_owned(),
            origin: format!("preset {n}"),
            dir: None,
            settings: api::settings::vehicle(n),
            given: (*n).to_owned(),
            files: Vec::new(),
        }
        .checked()
    }

    /// What the CLI's `--vehicle` takes: a preset name, else a file path.
    #[staticmethod]
    fn load(name_or_path: &str) -> PyResult<Self> {
        if drivetrain::PRESETS.iter().any(|(n, _)| *n == name_or_path) {
            return Self::preset(name_or_path);
        }
        if std::path::Path::new(name_or_path).exists() {
            return Self::from_file(PathBuf::from(name_or_path));
        }
        Self::preset(name_or_path)
    }

    /// A vehicle JSON file (relative paths against the current directory; part files it
    /// names against its own directory).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let text = drivetrain::read_text(&path).map_err(|e| err(e.to_string()))?;
        let shown = path.display().to_string();
        Self {
            settings: serde_json::json!({"file": shown, "sha256": api::settings::sha256(text.as_bytes())}),
            dir: Some(drivetrain::dir_of(&path).to_path_buf()),
            origin: shown.clone(),
            files: crate::files::absolute(api::inputs::vehicle("vehicle", &shown)),
            given: shown,
            text,
        }
        .checked()
    }

    /// A vehicle from JSON text (the Python side passes `json.dumps` of a dict); `name` labels
    /// it in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "dict"))]
    fn from_json(text: String, name: &str) -> PyResult<Self> {
        Self {
            settings: serde_json::json!({"dict": name, "sha256": api::settings::sha256(text.as_bytes())}),
            dir: None,
            origin: name.to_owned(),
            given: name.to_owned(),
            files: Vec::new(),
            text,
        }
        .checked()
    }

    /// The vehicle as the JSON a file would hold (part references resolved).
    fn to_json(&self) -> PyResult<String> {
        crate::to_json(&self.file().map_err(err)?)
    }

    /// The plausibility warnings (the vehicle is valid, or it could not have been made).
    fn warnings(&self) -> PyResult<Vec<String>> {
        Ok(self.assemble().map_err(err)?.1)
    }

    /// The display name.
    #[getter]
    fn name(&self) -> PyResult<String> {
        Ok(self.file().map_err(err)?.name)
    }

    /// Whether it has a battery and a motor.
    #[getter]
    fn is_hybrid(&self) -> PyResult<bool> {
        Ok(self.assemble().map_err(err)?.0.is_hybrid())
    }

    /// What results say about where it came from.
    #[getter]
    fn source(&self) -> PyResult<String> {
        crate::to_json(&self.settings)
    }

    fn __repr__(&self) -> String {
        format!("Vehicle({})", self.origin)
    }
}
