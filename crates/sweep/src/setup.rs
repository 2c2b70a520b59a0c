//! Reading a sweep file and checking all of it before anything runs: every axis value
//! applied alone to the base vehicle and its parts validated, every cycle loaded, every
//! method built.

use crate::axis;
use crate::error::SweepError;
use crate::file::{Method, SweepFile};
use crate::method::{self, Plan};
use drivetrain::{Powertrain, VehicleFile, PRESETS};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Most designs one sweep may have.
pub const MAX_DESIGNS: usize = 1_000_000;

/// Column names a row has already; an axis may not take one.
pub fn reserved() -> impl Iterator<Item = &'static str> {
    std::iter::once("design")
        .chain(crate::table::RESULT_COLUMNS)
        .chain(crate::table::TIMING_COLUMNS)
}

/// The designs of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub enum Designs {
    /// Every combination of the axes' values, the first axis varying slowest.
    Grid(Vec<Vec<f64>>),
    /// As listed, one value per axis.
    List(Vec<Vec<f64>>),
}

/// A cycle, loaded.
#[derive(Debug, Clone)]
pub struct CyclePlan {
    /// As given in the file.
    pub label: String,
    /// The trace.
    pub cycle: cycles::Cycle,
    /// SHA-256 of the trace file (built-in cycles: none).
    pub sha256: Option<String>,
}

/// A sweep, read and checked.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The file as parsed.
    pub file: SweepFile,
    /// The sweep file as given, for messages.
    pub origin: String,
    /// The base vehicle's JSON.
    pub base: Value,
    /// How the base vehicle is named in errors (`preset civic_ima_mt`, a path).
    pub base_label: String,
    /// SHA-256 of the base vehicle's JSON text.
    pub vehicle_sha256: String,
    /// Each axis's value that leaves the base as it is.
    pub base_values: Vec<f64>,
    /// The designs.
    pub designs: Designs,
    /// The cycles.
    pub cycles: Vec<CyclePlan>,
    /// The methods.
    pub methods: Vec<Plan>,
    /// SHA-256 over everything that shapes the results (the sweep, the vehicle, cycle and
    /// controller files, the program version): shards and resumed runs must agree on it.
    pub fingerprint: String,
    /// The files the sweep file names (vehicle, cycle traces, controllers), each with its
    /// field (`cycles[1]`): what an output may not land on.
    pub inputs: Vec<(String, PathBuf)>,
}

pub(crate) fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn name_ok(s: &str, extra: &[char]) -> bool {
    !s.is_empty()
        && s.len() <= 64
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || extra.contains(&c))
}

/// A path in the sweep file, against the sweep file's directory.
pub(crate) fn relative(dir: &Path, given: &str) -> PathBuf {
    let p = Path::new(given);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        dir.join(p)
    }
}

impl Sweep {
    /// Reads and checks the sweep file at `path` (against the current directory).
    pub fn load(path: &Path) -> Result<Self, SweepError> {
        let origin = path.display().to_string();
        let text = drivetrain::read_text(path).map_err(|e| SweepError::File {
            file: origin.clone(),
            detail: e.detail(),
        })?;
        let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
        Self::from_json(&origin, &text, &dir)
    }

    /// Parses and checks a sweep; relative paths inside resolve against `dir`.
    pub fn from_json(origin: &str, text: &str, dir: &Path) -> Result<Self, SweepError> {
        let file: SweepFile =
            drivetrain::parse_json(origin, text).map_err(|e| SweepError::File {
                file: origin.to_string(),
                detail: match e {
                    drivetrain::LoadError::Json { path, message, .. } => {
                        format!("{path}{}: {message}", axis_named(text, &path))
                    }
                    other => other.detail(),
                },
            })?;
        let field = |field: &str, detail: String| SweepError::Field {
            file: origin.to_string(),
            field: field.to_string(),
            detail,
        };
        if !name_ok(&file.name, &['-', '.']) {
            return Err(field(
                "name",
                format!(
                    "`{}`: use 1 to 64 letters, digits, `_`, `-` or `.`",
                    file.name
                ),
            ));
        }
        let (base_label, base_text) =
            vehicle_text(&file.vehicle, dir).map_err(|e| field("vehicle", e))?;
        let base: Value = serde_json::from_str(&base_text)
            .map_err(|e| field("vehicle", format!("{base_label}: {e}")))?;
        assemble(&base_label, &base).map_err(|e| field("vehicle", e))?;
        let mut sweep = Sweep {
            origin: origin.to_string(),
            vehicle_sha256: sha256(base_text.as_bytes()),
            base_values: Vec::new(),
            designs: Designs::List(Vec::new()),
            cycles: load_cycles(&file.cycles, dir).map_err(|(f, e)| field(&f, e))?,
            methods: method::plans(&file.methods, dir).map_err(|(f, e)| field(&f, e))?,
            inputs: input_files(&file, dir),
            base,
            base_label,
            file,
            fingerprint: String::new(),
        };
        sweep.check_axes()?;
        sweep.fingerprint = sweep.fingerprint_of(&base_text);
        Ok(sweep)
    }

    fn axis_error(&self, i: usize, detail: String) -> SweepError {
        let name = &self.file.axes[i].name;
        SweepError::Axis {
            file: self.origin.clone(),
            axis: if name.is_empty() {
                format!("axes[{i}]")
            } else {
                name.clone()
            },
            detail,
        }
    }

    /// Names, values, designs; then each distinct value of each axis on the base vehicle.
    fn check_axes(&mut self) -> Result<(), SweepError> {
        let axes = self.file.axes.clone();
        if axes.is_empty() {
            return Err(SweepError::Field {
                file: self.origin.clone(),
                field: "axes".into(),
                detail: "no axes: give at least one".into(),
            });
        }
        for (i, a) in axes.iter().enumerate() {
            if !name_ok(&a.name, &[]) || reserved().any(|r| r == a.name) {
                return Err(self.axis_error(i, format!("name `{}`: use 1 to 64 letters, digits or `_`, not one of the result columns ({})", a.name, reserved().collect::<Vec<_>>().join(", "))));
            }
            if axes[..i].iter().any(|b| b.name == a.name) {
                return Err(self.axis_error(i, "two axes have this name".into()));
            }
            let b = axis::base_value(a, &self.base).map_err(|e| self.axis_error(i, e))?;
            self.base_values.push(b);
        }
        self.designs = match &self.file.designs {
            None => {
                let mut all = Vec::new();
                for (i, a) in axes.iter().enumerate() {
                    all.push(axis::values(a).map_err(|e| self.axis_error(i, e))?);
                }
                let n = all
                    .iter()
                    .try_fold(1usize, |n, v| n.checked_mul(v.len()))
                    .filter(|n| *n <= MAX_DESIGNS);
                if n.is_none() {
                    return Err(SweepError::Field {
                        file: self.origin.clone(),
                        field: "axes".into(),
                        detail: format!("the full grid has more than {MAX_DESIGNS} designs"),
                    });
                }
                Designs::Grid(all)
            }
            Some(list) => Designs::List(self.list_designs(list)?),
        };
        for (i, a) in axes.iter().enumerate() {
            let mut seen: Vec<f64> = self.axis_values(i);
            seen.sort_by(f64::total_cmp);
            seen.dedup();
            for x in seen {
                let mut v = self.base.clone();
                axis::apply(a, x, self.base_values[i], &mut v)
                    .and_then(|_| parts_valid(&self.base_label, &v))
                    .map_err(|e| self.axis_error(i, format!("value {}: {e}", interp::Shown(x))))?;
            }
        }
        Ok(())
    }

    fn list_designs(&self, list: &[BTreeMap<String, f64>]) -> Result<Vec<Vec<f64>>, SweepError> {
        let axes = &self.file.axes;
        if let Some(i) = axes
            .iter()
            .position(|a| a.values.is_some() || a.range.is_some())
        {
            return Err(self.axis_error(i, "with a `designs` list the values come from each design: leave out `values` and `range`".into()));
        }
        if list.is_empty() || list.len() > MAX_DESIGNS {
            return Err(SweepError::Field {
                file: self.origin.clone(),
                field: "designs".into(),
                detail: format!("give 1 to {MAX_DESIGNS} designs, got {}", list.len()),
            });
        }
        let mut out = Vec::with_capacity(list.len());
        let mut seen = std::collections::HashMap::new();
        for (d, map) in list.iter().enumerate() {
            let field = |detail: String| SweepError::Field {
                file: self.origin.clone(),
                field: format!("designs[{d}]"),
                detail,
            };
            if let Some(k) = map.keys().find(|k| !axes.iter().any(|a| &a.name == *k)) {
                return Err(field(format!("`{k}` is not an axis")));
            }
            let mut row = Vec::with_capacity(axes.len());
            for (i, a) in axes.iter().enumerate() {
                let x = *map
                    .get(&a.name)
                    .ok_or_else(|| field(format!("no value for axis `{}`", a.name)))?;
                axis::check_value(a, x).map_err(|e| {
                    let x = interp::Shown(x);
                    self.axis_error(i, format!("designs[{d}] = {x}: {e}"))
                })?;
                row.push(x);
            }
            let keys: Vec<u64> = row.iter().map(|x| axis::key(*x)).collect();
            if let Some(j) = seen.insert(keys, d) {
                return Err(field(format!(
                    "repeats designs[{j}] (the same value on every axis): each design once"
                )));
            }
            out.push(row);
        }
        Ok(out)
    }

    /// Every value axis `i` takes (in grid or list order, with repeats in a list).
    fn axis_values(&self, i: usize) -> Vec<f64> {
        match &self.designs {
            Designs::Grid(v) => v[i].clone(),
            Designs::List(rows) => rows.iter().map(|r| r[i]).collect(),
        }
    }

    /// How many designs.
    pub fn n_designs(&self) -> usize {
        match &self.designs {
            Designs::Grid(v) => v.iter().map(Vec::len).product(),
            Designs::List(rows) => rows.len(),
        }
    }

    /// The axis values of design `id` (grid: mixed radix, the last axis fastest).
    pub fn design(&self, id: usize) -> Vec<f64> {
        match &self.designs {
            Designs::Grid(v) => {
                let mut rest = id;
                let mut out = vec![0.0; v.len()];
                for (i, vals) in v.iter().enumerate().rev() {
                    out[i] = vals[rest % vals.len()];
                    rest /= vals.len();
                }
                out
            }
            Designs::List(rows) => rows[id].clone(),
        }
    }

    /// The vehicle JSON of a design and the body mass its axes add.
    pub fn vehicle(&self, values: &[f64]) -> Result<(Value, f64), String> {
        let mut v = self.base.clone();
        let mut added = 0.0;
        for (i, (a, x)) in self.file.axes.iter().zip(values).enumerate() {
            added += axis::apply(a, *x, self.base_values[i], &mut v)
                .map_err(|e| format!("axis `{}` = {}: {e}", a.name, interp::Shown(*x)))?;
        }
        Ok((v, added))
    }

    fn fingerprint_of(&self, base_text: &str) -> String {
        let mut h = Sha256::new();
        h.update(serde_json::to_vec(&self.file).unwrap_or_default());
        h.update(base_text.as_bytes());
        for c in &self.cycles {
            h.update(c.sha256.as_deref().unwrap_or(&c.label).as_bytes());
        }
        for m in &self.methods {
            h.update(m.source_sha256().as_bytes());
        }
        h.update(env!("CARGO_PKG_VERSION").as_bytes());
        h.finalize().iter().map(|b| format!("{b:02x}")).collect()
    }

    /// The methods as written, for the settings.
    pub fn method_specs(&self) -> &[Method] {
        &self.file.methods
    }
}

/// The files `file` names, against `dir`: a vehicle that is no preset, cycles that are not
/// built in, controllers that are not built in.
fn input_files(file: &SweepFile, dir: &Path) -> Vec<(String, PathBuf)> {
    let mut out = Vec::new();
    if !PRESETS.iter().any(|(n, _)| *n == file.vehicle) {
        out.push(("vehicle".to_string(), relative(dir, &file.vehicle)));
    }
    for (i, c) in file.cycles.iter().enumerate() {
        if !cycles::builtin_names().contains(&c.as_str()) {
            out.push((format!("cycles[{i}]"), relative(dir, c)));
        }
    }
    for (i, m) in file.methods.iter().enumerate() {
        if let Method::Controller(c) = m {
            let name = c.controller.trim().to_ascii_lowercase().replace('_', "-");
            if !rules::CONTROLLER_NAMES.contains(&name.as_str()) {
                out.push((
                    format!("methods[{i}].controller"),
                    relative(dir, &c.controller),
                ));
            }
        }
    }
    out
}

/// ` (axis `NAME`)` when a parse error at `path` lies inside an axis that has a name.
fn axis_named(text: &str, path: &str) -> String {
    let Some(i) = path
        .strip_prefix("axes[")
        .and_then(|r| r.split(']').next())
        .and_then(|i| i.parse::<usize>().ok())
    else {
        return String::new();
    };
    serde_json::from_str::<Value>(text)
        .ok()
        .and_then(|v| Some(v.get("axes")?.get(i)?.get("name")?.as_str()?.to_string()))
        .map(|n| format!(" (axis `{n}`)"))
        .unwrap_or_default()
}

/// The base vehicle's name in errors and its JSON text: a preset, or a file.
fn vehicle_text(given: &str, dir: &Path) -> Result<(String, String), String> {
    if let Some((name, text)) = PRESETS.iter().find(|(n, _)| *n == given) {
        return Ok((format!("preset {name}"), (*text).to_string()));
    }
    let path = relative(dir, given);
    if !path.exists() {
        let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
        return Err(format!(
            "`{given}` is neither a preset ({}) nor a file ({} does not exist)",
            names.join(", "),
            path.display()
        ));
    }
    let text = drivetrain::read_text(&path).map_err(|e| e.to_string())?;
    Ok((path.display().to_string(), text))
}

/// Whether every part of a vehicle JSON is valid on its own (what one axis value must give;
/// whether the parts fit together, e.g. a battery that can feed the motor, depends on the
/// other axes and is a design's own outcome).
fn parts_valid(label: &str, v: &Value) -> Result<(), String> {
    let text = serde_json::to_string(v).map_err(|e| e.to_string())?;
    VehicleFile::from_json(label, &text)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// A vehicle JSON assembled by the normal loader, so every rule of a vehicle file holds.
pub fn assemble(label: &str, v: &Value) -> Result<Powertrain, String> {
    let text = serde_json::to_string(v).map_err(|e| e.to_string())?;
    let file = VehicleFile::from_json(label, &text).map_err(|e| e.to_string())?;
    Powertrain::assemble(file).map_err(|e| format!("{label}: {e}"))
}

fn load_cycles(given: &[String], dir: &Path) -> Result<Vec<CyclePlan>, (String, String)> {
    if given.is_empty() {
        return Err(("cycles".into(), "no cycles: give at least one".into()));
    }
    let mut out: Vec<CyclePlan> = Vec::new();
    for (i, c) in given.iter().enumerate() {
        let f = format!("cycles[{i}]");
        if out.iter().any(|p| p.label == *c) {
            return Err((f, format!("`{c}` is listed twice")));
        }
        let plan = match cycles::by_name(c) {
            Ok(cycle) => CyclePlan {
                label: c.clone(),
                cycle,
                sha256: None,
            },
            Err(_) => {
                let path = relative(dir, c);
                let cycle = cycles::resolve(&path.display().to_string())
                    .map_err(|e| (f.clone(), e.to_string()))?;
                let bytes = std::fs::read(&path).map_err(|e| (f.clone(), e.to_string()))?;
                CyclePlan {
                    label: c.clone(),
                    cycle,
                    sha256: Some(sha256(&bytes)),
                }
            }
        };
        out.push(plan);
    }
    Ok(out)
}
