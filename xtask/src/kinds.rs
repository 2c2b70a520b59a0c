//! `cargo xtask kinds`: every registered kind, and `--schema KIND` (the field table, or a JSON
//! Schema with `--json`); the tables of the vehicle file itself (`vehicle`, `body`) are
//! registered in `api::schema`.

use components::schema::schemas_for;

/// `kinds [--json]`: every kind with its role and summary, columns sized to the longest entry.
pub fn kinds(json: bool) -> Result<(), String> {
    let kinds = components::kinds();
    if json {
        say!(
            "{}",
            serde_json::to_string_pretty(&kinds).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    let wr = kinds.iter().map(|k| k.role.len()).max().unwrap_or(4);
    let wt = kinds.iter().map(|k| k.tag.len()).max().unwrap_or(4);
    for k in kinds {
        say!("{:<wr$}  {:<wt$}  {}", k.role, k.tag, k.summary);
    }
    say!("");
    say!("Fields of a kind: cargo xtask kinds --schema TAG (also `vehicle`, `body`; --json for a JSON Schema).");
    Ok(())
}

/// `kinds --schema TAG [--json]`.
pub fn schema(tag: &str, json: bool) -> Result<(), String> {
    let found = schemas_for(tag);
    if found.is_empty() {
        let Some(k) = components::kinds()
            .into_iter()
            .find(|k| k.tag == tag || format!("{}/{}", k.role, k.tag) == tag)
        else {
            let mut known: Vec<&str> = components::kinds().iter().map(|k| k.tag).collect();
            known.sort_unstable();
            known.dedup();
            return Err(format!(
                "no kind `{tag}`; known: vehicle, body, {}",
                known.join(", ")
            ));
        };
        // Registered without a field table (the layouts and the controllers live in other
        // crates): say where it is described rather than fail.
        say!("{} `{}`: {}", k.role, k.tag, k.summary);
        say!(
            "  no field table registered; {}",
            if k.role == "controller" {
                "its JSON is described in crates/rules/README.md, and `cargo xtask derive` writes one"
            } else {
                "see the vehicles/*.json presets"
            }
        );
        return Ok(());
    }
    if json {
        let all: Vec<serde_json::Value> = found.iter().map(|s| s.json_schema()).collect();
        let v = if all.len() == 1 {
            all.into_iter().next().unwrap_or_default()
        } else {
            serde_json::Value::Array(all)
        };
        say!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
        );
    } else {
        for s in found {
            say!("{}", s.text());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use components::schema::Presence as P;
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
