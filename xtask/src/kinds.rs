//! `cargo xtask kinds`: every registered kind, and `--schema KIND` (the field table, or a JSON
//! Schema with `--json`); also the tables of the vehicle file itself (`vehicle`, `body`).

use components::schema::{schemas_for, Bound as B, Field as F, Presence as P, Schema, Shape as S};

components::inventory::submit! { Schema { role: "vehicle", tag: "vehicle", notes: &[
    "Each component names its model by a \"type\" tag (`cargo xtask kinds`); `cargo xtask kinds --schema TAG` lists that kind's fields.",
    "Leave out motor and battery for a conventional car. Unknown fields are errors.",
], fields: &[
    F::new("name", S::Text, "-", B::None, P::Required, "Display name."),
    F::new("notes", S::Lines, "-", B::None, P::Value("[]"), "Sources and assumptions, for the reader."),
    F::new("body", S::Object, "-", B::None, P::Required, "Road load and wheels (`kinds --schema body`)."),
    F::new("architecture", S::Object, "-", B::None, P::Required, "Layout, a kind of role architecture (`kinds` lists them)."),
    F::new("engine", S::Object, "-", B::None, P::Required, "A kind of role engine."),
    F::new("motor", S::Object, "-", B::None, P::Computed("none: a conventional car"), "A kind of role motor."),
    F::new("generator", S::Object, "-", B::None, P::Computed("none"), "A kind of role motor: the second machine of a power split (EM1 on the sun gear)."),
    F::new("battery", S::Object, "-", B::None, P::Computed("none: a conventional car"), "A kind of role battery."),
    F::new("transmission", S::Object, "-", B::None, P::Required, "A kind of role transmission."),
    F::new("clutch", S::Object, "-", B::None, P::Computed("none"), "A kind of role clutch."),
]}}

components::inventory::submit! { Schema { role: "body", tag: "body", notes: &[
    "Road load F = m·g·c_r + ½·ρ·c_d·A_f·v² + (m + J_w/r_w² + shaft inertias)·a, grade included (thesis eq. 2.20-2.33).",
], fields: &[
    F::new("mass_kg", S::Number, "kg", B::Positive, P::Required, "Vehicle test mass."),
    F::new("drag_coefficient", S::Number, "-", B::Positive, P::Required, "Aerodynamic drag coefficient c_d (cars about 0.25-0.40)."),
    F::new("frontal_area_m2", S::Number, "m²", B::Positive, P::Required, "Frontal area A_f."),
    F::new("air_density_kg_m3", S::Number, "kg/m³", B::Positive, P::Value("1.22"), "Air density ρ."),
    F::new("rolling_resistance", S::Number, "-", B::NonNegative, P::Required, "Rolling resistance coefficient c_r (about 0.007-0.015)."),
    F::new("wheel_radius_m", S::Number, "m", B::Positive, P::Required, "Dynamic wheel radius r_w."),
    F::new("wheel_inertia_kg_m2", S::Number, "kg·m²", B::NonNegative, P::Required, "Inertia of all wheels together J_w."),
    F::new("aux_power_w", S::Number, "W", B::NonNegative, P::Required, "Constant auxiliary load (electrical in a hybrid, on the crank in a conventional car)."),
    F::new("aux_drive", S::Text, "-", B::None, P::Value("\"bus\""), "What drives a hybrid's auxiliaries: \"bus\" (electrical, on the battery bus) or \"crank\" (belt-driven: engine or motor pays them while the shaft turns, they stop with the engine when the clutch is open). A car without a battery has them on the crank."),
    F::new("ber_fraction", S::Number, "-", B::Closed(0.0, 1.0), P::Required, "Share of the braking power at the wheels that may go back through the drivetrain (front-axle stability)."),
    F::new("gravity_m_s2", S::Number, "m/s²", B::Positive, P::Value("9.81"), "Gravity."),
]}}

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
