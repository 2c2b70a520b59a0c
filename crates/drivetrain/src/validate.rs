//! `cargo xtask validate FILE`: a vehicle or a single component file, checked as a user wrote it.

use crate::vehicle::{parse_json, LoadError, VehicleFile};
use crate::Architecture;
use components::{Battery, Clutch, Engine, Motor, Transmission};

/// Validates JSON text: a vehicle (has `body`), or one component (has a `type` tag, whose
/// role decides the trait). Returns what was checked, e.g. `vehicle Civic IMA` or `engine willans_engine`.
pub fn validate_json(file: &str, text: &str) -> Result<String, LoadError> {
    let value: serde_json::Value = parse_json(file, text)?;
    let invalid = |source| LoadError::Invalid {
        file: file.to_string(),
        source,
    };
    if value.get("body").is_some() {
        let v = VehicleFile::from_json(file, text)?;
        return Ok(format!("vehicle {}", v.name));
    }
    let tag = value
        .get("type")
        .and_then(|t| t.as_str())
        .ok_or_else(|| LoadError::Json {
            file: file.to_string(),
            path: "(top level)".to_string(),
            message: "neither a vehicle (no `body`) nor a component (no `type`)".to_string(),
        })?;
    let role = components::kinds()
        .into_iter()
        .find(|k| k.tag == tag)
        .map(|k| k.role);
    match role {
        Some("engine") => parse_json::<Box<dyn Engine>>(file, text)?
            .validate()
            .map_err(invalid)?,
        Some("motor") => parse_json::<Box<dyn Motor>>(file, text)?
            .validate()
            .map_err(invalid)?,
        Some("battery") => parse_json::<Box<dyn Battery>>(file, text)?
            .validate()
            .map_err(invalid)?,
        Some("transmission") => parse_json::<Box<dyn Transmission>>(file, text)?
            .validate()
            .map_err(invalid)?,
        Some("clutch") => parse_json::<Box<dyn Clutch>>(file, text)?
            .validate()
            .map_err(invalid)?,
        Some("architecture") => {
            parse_json::<Box<dyn Architecture>>(file, text)?;
        }
        _ => {
            let known: Vec<&str> = components::kinds().iter().map(|k| k.tag).collect();
            return Err(LoadError::Json {
                file: file.to_string(),
                path: "type".to_string(),
                message: format!(
                    "unknown component type `{tag}`, expected one of {}",
                    known.join(", ")
                ),
            });
        }
    }
    Ok(format!("{} {tag}", role.unwrap_or("component")))
}
