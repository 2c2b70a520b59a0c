//! What produced a result: the `settings` object every JSON result carries (vehicle file and
//! its hash, cycle, model and every toggle, options, grid, program version), and the effective
//! model in words for the text output.

use crate::Result;
use drivetrain::{Toggles, PRESETS};
use serde_json::{json, Map, Value};
use sha2::{Digest, Sha256};

/// Hex SHA-256 of `bytes` (what `sha256sum` prints).
pub fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// A vehicle as given: preset name or file, with the hash of the JSON text it was read from.
pub fn vehicle(given: &str) -> Value {
    if let Some((name, text)) = PRESETS.iter().find(|(n, _)| *n == given) {
        return json!({"preset": name, "file": format!("vehicles/{name}.json"), "sha256": sha256(text.as_bytes())});
    }
    match std::fs::read(given) {
        Ok(bytes) => json!({"file": given, "sha256": sha256(&bytes)}),
        Err(_) => json!({"file": given}),
    }
}

/// A cycle as given: a built-in name, or a file with its hash.
pub fn cycle(given: &str) -> Value {
    let builtin = cycles::builtin_names()
        .iter()
        .any(|n| n.eq_ignore_ascii_case(given.trim()));
    if builtin || cycles::by_name(given).is_ok() {
        return json!({"built_in": given.trim().to_ascii_lowercase()});
    }
    match std::fs::read(given) {
        Ok(bytes) => json!({"file": given, "sha256": sha256(&bytes)}),
        Err(_) => json!({"file": given}),
    }
}

/// The toggles that differ from the named model's, as `(name, value)`.
fn changed(model: &str, t: &Toggles) -> Vec<(String, Value)> {
    let base = Toggles::model(model).map(|b| serde_json::to_value(b).unwrap_or_default());
    let now = serde_json::to_value(t).unwrap_or_default();
    let (Some(Value::Object(base)), Value::Object(now)) = (base, now) else {
        return Vec::new();
    };
    now.iter()
        .filter(|(k, v)| base.get(*k) != Some(v))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect()
}

/// The model in words: `model V + optimal gears + engine off in M and BER + auxiliaries off`.
pub fn effective_model(model: &str, t: &Toggles, optimal_gears: bool) -> String {
    let mut s = format!("model {}", model.trim());
    if let Some(e) = t.constant_eta_s {
        s.push_str(&format!(" (eta_s = {e})"));
    }
    if optimal_gears {
        s.push_str(" + optimal gears");
    }
    for (name, v) in changed(model, t) {
        let words = match (name.as_str(), v.as_bool()) {
            ("constant_eta_s", _) => continue,
            ("engine_off_unloaded", Some(true)) => "engine off in M and BER".to_owned(),
            (_, Some(true)) => format!("{} on", name.replace('_', " ")),
            (_, Some(false)) => format!("{} off", name.replace('_', " ")),
            (_, None) => format!("{} = {v}", name.replace('_', " ")),
        };
        s.push_str(&format!(" + {words}"));
    }
    s
}

/// The settings of a model run: model name, effective model, every toggle, the overrides.
pub fn model(model: &str, t: &Toggles, optimal_gears: bool) -> Map<String, Value> {
    let mut m = Map::new();
    m.insert("model".into(), json!(model.trim()));
    m.insert(
        "effective_model".into(),
        json!(effective_model(model, t, optimal_gears)),
    );
    m.insert(
        "toggles".into(),
        serde_json::to_value(t).unwrap_or_default(),
    );
    let overrides: Map<String, Value> = changed(model, t).into_iter().collect();
    m.insert(
        "toggles_changed_from_model".into(),
        Value::Object(overrides),
    );
    m
}

/// `result` (a serialized library result) with `settings` added at its top level.
pub fn wrap(result: &impl serde::Serialize, settings: Map<String, Value>) -> Result<Value> {
    let mut v = serde_json::to_value(result)?;
    let Value::Object(obj) = &mut v else {
        return Ok(json!({"settings": settings, "result": v}));
    };
    obj.insert("settings".into(), Value::Object(settings));
    Ok(v)
}

/// The DP kernel this process's solves run on, by name: `convex` (the default) or
/// `reference` as the environment variable [`dp::KERNEL_ENV`] says, or why its value is not
/// one (the front ends refuse that before a run). Results are the same on either, bit for
/// bit; the study's `timings.json` records it beside the seconds it measures.
pub fn dp_kernel() -> Result<&'static str> {
    dp::Kernel::from_env()
        .map(kernel_name)
        .map_err(crate::Error::Option)
}

/// The DP kernel this process's solves do run on ([`dp::Kernel::configured`]), by name: what
/// a result's record says.
pub fn dp_kernel_in_use() -> &'static str {
    kernel_name(dp::Kernel::configured())
}

fn kernel_name(k: dp::Kernel) -> &'static str {
    match k {
        dp::Kernel::Reference => "reference",
        dp::Kernel::Convex { .. } => "convex",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn effective_model_names_every_override() {
        let mut t = Toggles::model("V").unwrap();
        assert_eq!(effective_model("V", &t, false), "model V");
        t.engine_off_unloaded = true;
        t.auxiliaries = false;
        assert_eq!(
            effective_model("V", &t, true),
            "model V + optimal gears + auxiliaries off + engine off in M and BER"
        );
        let m = model("V", &t, true);
        assert_eq!(m["toggles_changed_from_model"]["auxiliaries"], false);
        assert_eq!(m["toggles"]["engine_off_unloaded"], true);
    }

    #[test]
    fn sha256_is_the_standard_one() {
        assert_eq!(
            sha256(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
