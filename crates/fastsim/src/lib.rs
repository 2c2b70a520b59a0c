//! A FASTSim 3.1 vehicle file (YAML, as `fastsim.Vehicle.to_yaml()` writes it) read into this
//! project's vehicle file, as a JSON value the vehicle loader checks like any other.
//!
//! NREL's FASTSim (Apache-2.0) describes a car by powers and efficiency curves over the
//! fraction of peak power, with no shaft speeds. The conversion keeps FASTSim's values and
//! names every assumption in the vehicle's `notes`:
//!
//! - the engine becomes a `power_efficiency_engine` (fuel power = P / η(P / P_max)) and the
//!   machine a `power_efficiency_motor`; the speeds they need, which FASTSim has not, come
//!   from a fixed 1-speed gearing ([`gearing`]), and fuel and losses do not depend on them;
//! - the body has FASTSim's mass (its own sum, `mass_kilograms`), drag, rolling resistance,
//!   wheels and auxiliaries, with the air density and gravity FASTSim 3.1 uses in its
//!   equations (1.17285 kg/m³ and 9.8 m/s², measured from its step histories; its history
//!   column of air density says 1.2);
//! - the transmission is the 1-speed box at FASTSim's constant efficiency.
//!
//! A powertrain or a model that cannot be represented (a BEV, a thermal model, a cabin or
//! HVAC model, an efficiency that is not a curve over power) is refused with the reason.

mod convert;
mod yaml;

pub use convert::{gearing, Gearing};

use serde_json::Value;

/// Why a FASTSim file could not be imported: the file, the YAML field (a dotted path from the
/// root, empty for the whole file) and the reason.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}: {}{why}", if field.is_empty() { String::new() } else { format!("`{field}` ") })]
pub struct ImportError {
    /// The file, as it was named.
    pub file: String,
    /// The field, e.g. `pt_type.Conv.fc.pwr_out_max_watts`.
    pub field: String,
    /// What is wrong with it.
    pub why: String,
}

impl ImportError {
    /// An error at `field` of a file named later (by [`vehicle_json`]).
    pub(crate) fn field(field: &str, why: &str) -> Self {
        Self {
            file: String::new(),
            field: field.to_owned(),
            why: why.to_owned(),
        }
    }
}

/// Whether a path names a FASTSim file by its extension (`.yaml` or `.yml`, any case).
pub fn is_fastsim_path(path: &std::path::Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"))
}

/// The vehicle file equivalent to FASTSim vehicle `yaml`; `file` names it in errors and in the
/// vehicle's notes.
pub fn vehicle_json(yaml: &str, file: &str) -> Result<Value, ImportError> {
    let named = |mut e: ImportError| {
        e.file = file.to_owned();
        e
    };
    let root: yaml_serde::Value = yaml_serde::from_str(yaml).map_err(|e| {
        named(ImportError::field(
            "",
            &format!("is not a FASTSim vehicle (YAML): {e}"),
        ))
    })?;
    if !root.is_mapping() {
        return Err(named(ImportError::field(
            "",
            "is not a FASTSim vehicle: the YAML is not a mapping of fields",
        )));
    }
    convert::vehicle(&yaml::Found::root(&root), file).map_err(named)
}
