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
//! - the transmission is the 1-speed box at FASTSim's constant efficiency;
//! - an HEV's battery becomes a `constant_efficiency_battery` and the car the `parallel`
//!   layout, engine and machine on one shaft ahead of the box, as FASTSim adds their powers.
//!
//! A powertrain or a model that cannot be represented (a BEV, a thermal model, a cabin or
//! HVAC model, an efficiency that is not a curve over power) is refused with the reason.

mod convert;
mod hybrid;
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

/// The vehicle file's text: [`vehicle_json`] pretty-printed with its keys in the order of the
/// project's own files (`name`, a component's `type`, `source` and `notes` first, then the
/// vehicle's parts from body to clutch, the rest alphabetical), so that a reader finds what
/// the file is at its top instead of after `architecture` and `body`.
pub fn vehicle_text(yaml: &str, file: &str) -> Result<String, ImportError> {
    let value = vehicle_json(yaml, file)?;
    let mut text = serde_json::to_string_pretty(&Ordered(&value)).map_err(|e| {
        let mut err = ImportError::field("", &format!("could not be written as JSON: {e}"));
        err.file = file.to_owned();
        err
    })?;
    text.push('\n');
    Ok(text)
}

/// Keys written first, in this order, where an object has them.
const FIRST_KEYS: [&str; 12] = [
    "name",
    "type",
    "source",
    "notes",
    "body",
    "architecture",
    "engine",
    "motor",
    "generator",
    "battery",
    "transmission",
    "clutch",
];

/// A JSON value serialized with its objects' keys in [`FIRST_KEYS`] order (serde_json's map
/// is sorted, and its `preserve_order` would change every other file the workspace writes).
struct Ordered<'a>(&'a Value);

impl serde::Serialize for Ordered<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::{SerializeMap, SerializeSeq};
        match self.0 {
            Value::Object(m) => {
                let first = FIRST_KEYS.iter().copied().filter(|k| m.contains_key(*k));
                let rest = m
                    .keys()
                    .map(String::as_str)
                    .filter(|k| !FIRST_KEYS.contains(k));
                let mut out = s.serialize_map(Some(m.len()))?;
                for k in first.chain(rest) {
                    out.serialize_entry(k, &Ordered(&m[k]))?;
                }
                out.end()
            }
            Value::Array(a) => {
                let mut out = s.serialize_seq(Some(a.len()))?;
                for x in a {
                    out.serialize_element(&Ordered(x))?;
                }
                out.end()
            }
            Value::Null | Value::Bool(_) | Value::Number(_) | Value::String(_) => {
                self.0.serialize(s)
            }
        }
    }
}
