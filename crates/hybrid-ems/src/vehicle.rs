//! A loaded vehicle: the JSON text it was read from (a snapshot: a file changed later does
//! not change it), the car assembled from it once, its plausibility warnings, the record a
//! result's settings give of it, and the files it was read from.

use crate::warnings::{self, Warning};
use crate::{settings, Error, Input, Result};
use drivetrain::{dir_of, read_text, Powertrain, VehicleFile, PRESETS};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A vehicle file the vehicle was read from, for outputs to be checked against.
#[derive(Debug, Clone, PartialEq)]
struct File {
    /// The part slot it fills, or `None` for the vehicle file itself.
    slot: Option<&'static str>,
    /// The path as read (relative paths against the current directory of the load).
    shown: PathBuf,
    /// The same path made absolute when the vehicle was loaded.
    absolute: PathBuf,
}

/// A vehicle, checked whole when loaded: a preset, a JSON file or JSON text.
#[derive(Debug, Clone)]
pub struct Vehicle {
    text: String,
    origin: String,
    dir: Option<PathBuf>,
    given: String,
    source: Value,
    files: Vec<File>,
    pub(crate) car: Arc<Powertrain>,
    warnings: Vec<Warning>,
}

impl Vehicle {
    /// What the CLI's `--vehicle` takes: a preset name, else a file path (against the current
    /// directory); neither is an error listing the presets.
    pub fn load(name_or_path: &str) -> Result<Self> {
        if PRESETS.iter().any(|(n, _)| *n == name_or_path) {
            return Self::preset(name_or_path);
        }
        if Path::new(name_or_path).exists() {
            return Self::from_file(Path::new(name_or_path));
        }
        Self::preset(name_or_path)
    }

    /// A preset by name ([`presets`](crate::presets) lists them).
    pub fn preset(name: &str) -> Result<Self> {
        let Some((n, text)) = PRESETS.iter().find(|(n, _)| *n == name) else {
            return Err(drivetrain::LoadError::NotFound {
                name: name.to_owned(),
                presets: crate::presets().join(", "),
            }
            .into());
        };
        Self::assembled(
            (*text).to_owned(),
            format!("preset {n}"),
            None,
            (*n).to_owned(),
            settings::vehicle(n),
            Vec::new(),
        )
    }

    /// A vehicle JSON file; part files it names resolve against its directory. A `.yaml` or
    /// `.yml` file is a FASTSim 3.1 vehicle, imported as [`import_fastsim`] does.
    pub fn from_file(path: &Path) -> Result<Self> {
        if fastsim::is_fastsim_path(path) {
            return Self::from_fastsim(path);
        }
        let text = read_text(path)?;
        let shown = path.display().to_string();
        let mut files = vec![File {
            slot: None,
            shown: path.to_path_buf(),
            absolute: absolute(path),
        }];
        files.extend(
            crate::inputs::part_files(path)
                .into_iter()
                .map(|(slot, part)| File {
                    slot: Some(slot),
                    absolute: absolute(&part),
                    shown: part,
                }),
        );
        let source = json!({"file": shown, "sha256": settings::sha256(text.as_bytes())});
        let dir = Some(dir_of(path).to_path_buf());
        Self::assembled(text, shown.clone(), dir, shown, source, files)
    }

    /// A FASTSim 3.1 vehicle file (YAML), through the JSON vehicle file it is equivalent to;
    /// the settings' source gives the YAML's SHA-256.
    fn from_fastsim(path: &Path) -> Result<Self> {
        let yaml = read_text(path)?;
        let shown = path.display().to_string();
        let text = fastsim_json(&yaml, &shown)?;
        let files = vec![File {
            slot: None,
            shown: path.to_path_buf(),
            absolute: absolute(path),
        }];
        let source = json!({"file": shown, "format": "fastsim", "sha256": settings::sha256(yaml.as_bytes())});
        let dir = Some(dir_of(path).to_path_buf());
        Self::assembled(text, shown.clone(), dir, shown, source, files)
    }

    /// A vehicle from JSON text shaped as a vehicle file; `name` labels it in messages and
    /// in the settings of its results. Part references may name library parts only.
    pub fn from_json(text: &str, name: &str) -> Result<Self> {
        let source = json!({"dict": name, "sha256": settings::sha256(text.as_bytes())});
        Self::assembled(
            text.to_owned(),
            name.to_owned(),
            None,
            name.to_owned(),
            source,
            Vec::new(),
        )
    }

    /// A vehicle from the text of a FASTSim 3.1 vehicle file (YAML), imported as
    /// [`import_fastsim`] does; `name` labels it in messages and in the notes.
    pub fn from_fastsim_yaml(yaml: &str, name: &str) -> Result<Self> {
        let text = fastsim_json(yaml, name)?;
        let source =
            json!({"dict": name, "format": "fastsim", "sha256": settings::sha256(yaml.as_bytes())});
        Self::assembled(
            text,
            name.to_owned(),
            None,
            name.to_owned(),
            source,
            Vec::new(),
        )
    }

    fn assembled(
        text: String,
        origin: String,
        dir: Option<PathBuf>,
        given: String,
        source: Value,
        files: Vec<File>,
    ) -> Result<Self> {
        let file = VehicleFile::from_json_in(&origin, &text, dir.as_deref())?;
        let (ah, volts) = warnings::facts(&file);
        let mut found = warnings::parts(&file);
        let car = Powertrain::assemble(file).map_err(|e| Error::Input(format!("{given}: {e}")))?;
        found.extend(warnings::car(&car, ah, volts));
        Ok(Self {
            warnings: warnings::on(&given, found),
            car: Arc::new(car),
            text,
            origin,
            dir,
            given,
            source,
            files,
        })
    }

    /// The display name (`name` of the file).
    pub fn name(&self) -> &str {
        self.car.name()
    }

    /// Whether it has a battery and a motor.
    pub fn is_hybrid(&self) -> bool {
        self.car.is_hybrid()
    }

    /// Its plausibility warnings (the part references' first, then the car's).
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// How messages name it: the argument as given (a preset's name, the path), or the
    /// name given to [`Vehicle::from_json`].
    pub fn given(&self) -> &str {
        &self.given
    }

    /// What the settings of a result say about it: preset, file or text, with the SHA-256
    /// of the JSON it was read from.
    pub fn source(&self) -> &Value {
        &self.source
    }

    /// The JSON text it was read from.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The vehicle as the JSON a file would hold, part references resolved.
    pub fn to_json(&self) -> Result<String> {
        let file = VehicleFile::from_json_in(&self.origin, &self.text, self.dir.as_deref())?;
        Ok(serde_json::to_string(&file)?)
    }

    /// The files it was read from (the vehicle file, then the part files it names), each
    /// named as `option FILE` in messages (`vehicle` for the Python package, `--vehicle` for
    /// the CLI), with the path made absolute when it was loaded.
    pub fn inputs(&self, option: &str) -> Vec<Input> {
        self.files
            .iter()
            .map(|f| match f.slot {
                None => (format!("{option} {}", self.given), f.absolute.clone()),
                Some(slot) => (
                    format!(
                        "part `{slot}` of {option} {} ({})",
                        self.given,
                        f.shown.display()
                    ),
                    f.absolute.clone(),
                ),
            })
            .collect()
    }

    /// The assembled car, for what this API does not wrap (its parts' maps and ratings, its
    /// layout's queries). Its methods are `drivetrain`'s.
    pub fn powertrain(&self) -> &Powertrain {
        &self.car
    }

    /// The assembled car, owned.
    pub fn into_powertrain(self) -> Result<Powertrain> {
        match Arc::try_unwrap(self.car) {
            Ok(car) => Ok(car),
            // Shared with a clone: assemble another (assembly is deterministic).
            Err(_) => {
                let file =
                    VehicleFile::from_json_in(&self.origin, &self.text, self.dir.as_deref())?;
                Powertrain::assemble(file).map_err(|e| Error::Input(format!("{}: {e}", self.given)))
            }
        }
    }
}

/// `p` against the current directory now (a later change of directory does not move it).
fn absolute(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
}

/// The vehicle file (JSON text, as `cargo xtask import fastsim` writes it) equivalent to the
/// FASTSim 3.1 vehicle file at `path`: FASTSim's values, every assumption in its `notes`.
pub fn import_fastsim(path: &Path) -> Result<String> {
    let yaml = read_text(path)?;
    fastsim_json(&yaml, &path.display().to_string())
}

fn fastsim_json(yaml: &str, shown: &str) -> Result<String> {
    fastsim::vehicle_text(yaml, shown).map_err(|e| Error::Input(e.to_string()))
}
