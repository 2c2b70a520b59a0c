//! What a user can name: the registered kinds and their field tables, the presets, the
//! built-in cycles and controllers, the component library.

use crate::{CycleSummary, Error, Result};
use serde_json::Value;

/// A registered kind: its `"type"` tag, its role and what it models.
pub use components::Kind;

/// Every registered kind, sorted by role then tag (`kinds --json`).
pub fn kinds() -> Vec<Kind> {
    components::kinds()
}

/// What `kinds --schema KIND` finds.
#[derive(Debug, Clone, PartialEq)]
pub enum SchemaLookup {
    /// The field tables registered under the name (one, or one per role that has the tag).
    Tables(Vec<SchemaTable>),
    /// A kind registered without a field table (the layouts and the controllers live in
    /// other crates), with where it is described.
    Unregistered {
        /// The kind.
        kind: Kind,
        /// Where its JSON is described.
        described: &'static str,
    },
}

/// One field table: as text (`kinds --schema`) and as a JSON Schema (`--json`).
#[derive(Debug, Clone, PartialEq)]
pub struct SchemaTable {
    /// The table in words: unit, range, default and meaning of each field.
    pub text: String,
    /// The JSON Schema.
    pub json: Value,
}

impl SchemaLookup {
    /// The JSON Schema: one table's, or an array of them.
    pub fn json(&self) -> Option<Value> {
        match self {
            SchemaLookup::Tables(t) if t.len() == 1 => Some(t[0].json.clone()),
            SchemaLookup::Tables(t) => {
                Some(Value::Array(t.iter().map(|s| s.json.clone()).collect()))
            }
            SchemaLookup::Unregistered { .. } => None,
        }
    }
}

/// The field tables of a kind (its tag, `role/tag`, or `vehicle`, `body`); a name no kind
/// has is an error listing the known tags.
pub fn schema(tag: &str) -> Result<SchemaLookup> {
    let found = components::schema::schemas_for(tag);
    if !found.is_empty() {
        return Ok(SchemaLookup::Tables(
            found
                .iter()
                .map(|s| SchemaTable {
                    text: s.text(),
                    json: s.json_schema(),
                })
                .collect(),
        ));
    }
    let Some(kind) = components::kinds()
        .into_iter()
        .find(|k| k.tag == tag || format!("{}/{}", k.role, k.tag) == tag)
    else {
        let mut known: Vec<&str> = components::kinds().iter().map(|k| k.tag).collect();
        known.sort_unstable();
        known.dedup();
        return Err(Error::Input(format!(
            "no kind `{tag}`; known: vehicle, body, {}",
            known.join(", ")
        )));
    };
    let described = if kind.role == "controller" {
        "its JSON is described in crates/rules/README.md, and `cargo xtask derive` writes one"
    } else {
        "see the vehicles/*.json presets"
    };
    Ok(SchemaLookup::Unregistered { kind, described })
}

/// The preset vehicle names.
pub fn presets() -> Vec<&'static str> {
    drivetrain::PRESETS.iter().map(|(n, _)| *n).collect()
}

/// The JSON text of the preset `name` (what `Vehicle::preset` reads), if there is one.
pub fn preset_text(name: &str) -> Option<&'static str> {
    drivetrain::PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}

/// The built-in cycles' names.
pub fn cycle_names() -> &'static [&'static str] {
    cycles::builtin_names()
}

/// The built-in cycles with duration, distance, top speed and idle share (`cycles --json`).
pub fn cycles() -> Result<Vec<CycleSummary>> {
    Ok(cycles::builtin_summaries()?)
}

/// The same as a table (`cycles`).
pub fn cycles_text(summaries: &[CycleSummary]) -> String {
    cycles::format_summaries(summaries)
}

/// The built-in controller names `simulate` takes.
pub fn controllers() -> Vec<&'static str> {
    rules::CONTROLLER_NAMES.to_vec()
}

#[cfg(test)]
mod tests {
    use components::schema::{schemas_for, Presence as P};
    use std::collections::BTreeSet;

    /// The vehicle and body tables name exactly what a preset serializes to.
    #[test]
    fn vehicle_and_body_tables_match_the_file() {
        for (name, text) in drivetrain::PRESETS {
            let v = drivetrain::VehicleFile::from_json(name, text).expect("preset");
            let out = serde_json::to_value(&v).expect("serializes");
            for (table, value) in [("vehicle", &out), ("body", &out["body"])] {
                let names: BTreeSet<&str> = schemas_for(table)[0]
                    .fields
                    .iter()
                    .map(|f| f.name)
                    .collect();
                for key in value.as_object().expect("object").keys() {
                    assert!(
                        names.contains(key.as_str()),
                        "{table}: `{key}` not in the table"
                    );
                }
                for f in schemas_for(table)[0].fields {
                    if f.presence == P::Required {
                        assert!(value.get(f.name).is_some(), "{table}.{}", f.name);
                    }
                }
            }
        }
    }
}
