//! `cargo xtask validate FILE`: a vehicle (assembled whole) or a single component file,
//! checked as a user wrote it.

use crate::layout::Architecture;
use crate::vehicle::{parse_json, LoadError, VehicleFile};
use components::{Battery, Clutch, Engine, Motor, Transmission};
use std::path::Path;

/// Validates JSON text: a vehicle (has `body`), or one component (has a `type` tag, whose
/// role decides the trait). Returns what was checked, e.g. `vehicle Civic IMA` or `engine willans_engine`.
pub fn validate_json(file: &str, text: &str) -> Result<String, LoadError> {
    validate_json_in(file, text, None)
}

/// As [`validate_json`], a vehicle's part file paths resolved against `dir` (its directory);
/// for a vehicle, each part reference follows on a line of its own with its scale factor.
pub fn validate_json_in(file: &str, text: &str, dir: Option<&Path>) -> Result<String, LoadError> {
    let value: serde_json::Value = parse_json(file, text)?;
    let invalid = |source| LoadError::Invalid {
        file: file.to_string(),
        source,
    };
    if value.get("body").is_some() {
        // The whole assembly, as every command does it: a file that `validate` calls ok
        // is one the commands accept.
        let v = VehicleFile::from_json_in(file, text, dir)?;
        let mut what = format!("vehicle {}", v.name);
        for p in &v.parts {
            what.push_str(&format!("\n  {p}"));
        }
        crate::Powertrain::assemble(v).map_err(invalid)?;
        return Ok(what);
    }
    let tag = value
        .get("type")
        .and_then(|t| t.as_str())
        .ok_or_else(|| LoadError::Json {
            file: file.to_string(),
            path: "(top level)".to_string(),
            message: "neither a vehicle (no `body`) nor a component (no `type`)".to_string(),
        })?;
    // A tag may name kinds of two roles (`cvt` is a layout and a transmission): components
    // are tried first, the field-less layout last, and the first role that parses decides.
    let mut roles: Vec<&str> = components::kinds()
        .into_iter()
        .filter(|k| k.tag == tag)
        .map(|k| k.role)
        .collect();
    roles.sort_by_key(|r| *r == "architecture");
    let mut first_error = None;
    for role in roles {
        let parsed = match role {
            "engine" => parse_json::<Box<dyn Engine>>(file, text).map(|c| c.validate()),
            "motor" => parse_json::<Box<dyn Motor>>(file, text).map(|c| c.validate()),
            "battery" => parse_json::<Box<dyn Battery>>(file, text).map(|c| c.validate()),
            "transmission" => parse_json::<Box<dyn Transmission>>(file, text).map(|c| c.validate()),
            "clutch" => parse_json::<Box<dyn Clutch>>(file, text).map(|c| c.validate()),
            "architecture" => parse_json::<Box<dyn Architecture>>(file, text).map(|_| Ok(())),
            _ => continue,
        };
        match parsed {
            Ok(checked) => {
                checked.map_err(invalid)?;
                return Ok(format!("{role} {tag}"));
            }
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    if let Some(e) = first_error {
        return Err(e);
    }
    let mut known: Vec<&str> = components::kinds().iter().map(|k| k.tag).collect();
    known.sort_unstable();
    known.dedup();
    Err(LoadError::Json {
        file: file.to_string(),
        path: "type".to_string(),
        message: format!(
            "unknown component type `{tag}`, expected one of {}",
            known.join(", ")
        ),
    })
}
