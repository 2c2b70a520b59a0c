//! `validate`: a vehicle (assembled whole), a component or a controller file checked, with
//! the plausibility warnings of what it holds.

use crate::warnings::{self, Warning};
use crate::{Error, Result};
use std::path::Path;

/// A file that passed: what it is, and what looks odd in it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Validated {
    /// What the file holds (`vehicle NAME`, `engine tabulated_engine`, `controller ecms`).
    pub what: String,
    /// Its plausibility warnings.
    pub warnings: Vec<Warning>,
}

/// Checks a vehicle, component or controller file (against the current directory; part
/// files a vehicle names against its own directory).
pub fn validate(file: &Path) -> Result<Validated> {
    // A FASTSim file is checked as the vehicle file it imports to.
    let text = if fastsim::is_fastsim_path(file) {
        crate::import_fastsim(file)?
    } else {
        drivetrain::read_text(file)?
    };
    let name = file.display().to_string();
    let tag = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| v.get("type")?.as_str().map(str::to_owned));
    let controller = tag.as_deref().filter(|t| {
        components::kinds()
            .iter()
            .any(|k| k.tag == *t && k.role == "controller")
    });
    let what = match controller {
        Some(t) => {
            rules::controller_from_json(&text).map_err(|e| Error::from(e).within(&name))?;
            format!("controller {t}")
        }
        None => drivetrain::validate_json_in(&name, &text, Some(drivetrain::dir_of(file)))?,
    };
    let found = warnings::of_file(&name, &text, drivetrain::dir_of(file));
    Ok(Validated {
        what,
        warnings: warnings::on(&name, found),
    })
}
