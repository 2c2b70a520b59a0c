//! The `settings` record of `summary.json`: the options of the run, every preset and built-in
//! cycle with the hash of its data, and the program that ran it. Deterministic, so two runs
//! write the same `summary.json`.

use serde_json::{json, Map, Value};

/// The settings of a study run with options `quick`, `fine`, `only`, on `grid_j`, made by
/// `program`.
pub fn study(quick: bool, fine: bool, only: Option<&str>, grid_j: f64, program: &Value) -> Value {
    let presets: Map<String, Value> = hybrid_ems::presets()
        .into_iter()
        .map(|n| {
            let text = hybrid_ems::preset_text(n).unwrap_or_default();
            (n.to_owned(), json!(hybrid_ems::sha256(text.as_bytes())))
        })
        .collect();
    json!({
        "command": "study",
        "quick": quick,
        "fine": fine,
        "only": only,
        "grid_j": grid_j,
        "vehicles_sha256": presets,
        "cycles": hybrid_ems::cycle_names(),
        "program": program,
    })
}
