//! ADVISOR data for tests: the project's shipped copies (`data/advisor/*.json`, already in the
//! `tabulated_engine` / `tabulated_motor` format), and adapters from ADVISOR's own JSON exports
//! in `../shared/data/advisor/` that check those copies where that folder exists.

use serde_json::{json, Value};

/// A shipped copy by name (`FC_INSIGHT`), from `data/advisor/` of this repository.
pub fn shipped(name: &str) -> Value {
    let path = test_support::project_file(&format!("data/advisor/{name}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path:?}: {e}"))
}

/// The shipped Insight engine, with the idle fuel the example vehicle gives (the map's value at
/// its lowest speed and torque, an upper bound, since the map has no zero-torque column).
pub fn insight_engine(with_idle_fuel: bool) -> Value {
    let mut e = shipped("FC_INSIGHT");
    if with_idle_fuel {
        e["idle_fuel_g_s"] = e["fuel_map_g_s"][0][0].clone();
    }
    e
}

/// The shipped Insight motor (`MC_INSIGHT_draft`, 144 V).
pub fn insight_motor() -> Value {
    shipped("MC_INSIGHT_draft")
}

/// The numbers of an array field `v[key]` of a shipped copy.
pub fn nums(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is an array"))
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// The rows of a 2-D field `v[key]` of a shipped copy.
pub fn table(v: &Value, key: &str) -> Vec<Vec<f64>> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is an array"))
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect()
}

/// ADVISOR's own export by name from `../shared/data/advisor/`; `None` (a visible skip) when
/// that folder is absent, a failure then if `HYBRID_EMS_REQUIRE_SHARED=1`.
pub fn shared(name: &str) -> Option<Value> {
    let path = test_support::shared(&format!("data/advisor/{name}.json"))?;
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{path:?} (shared ADVISOR data, read-only): {e}"));
    Some(serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path:?}: {e}")))
}

/// The numbers of an array field `v[key]["values"]`.
pub fn values(v: &Value, key: &str) -> Vec<f64> {
    v[key]["values"]
        .as_array()
        .unwrap_or_else(|| panic!("{key}.values is an array"))
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// The rows of a 2-D field `v[key]["values"]`.
pub fn rows(v: &Value, key: &str) -> Vec<Vec<f64>> {
    v[key]["values"]
        .as_array()
        .unwrap_or_else(|| panic!("{key}.values is an array"))
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect()
}

/// A scalar field `v[key]["value"]`.
pub fn scalar(v: &Value, key: &str) -> f64 {
    v[key]["value"]
        .as_f64()
        .unwrap_or_else(|| panic!("{key}.value"))
}

/// `tabulated_engine` JSON from an ADVISOR fuel-converter file (units as the file states:
/// rad/s, N·m, g/s, J/g, g/l). The map has no zero-torque column, so the adapter gives the
/// idle fuel as the map's value at the lowest speed and torque (an upper bound) unless
/// `with_idle_fuel` is false. Closed-throttle torque (negative in ADVISOR) becomes drag.
pub fn engine(fc: &Value, with_idle_fuel: bool) -> Value {
    assert_eq!(fc["speed_breakpoints"]["units"], "rad/s");
    assert_eq!(fc["torque_breakpoints"]["units"], "N*m");
    assert_eq!(fc["fuel_map"]["units"], "g/s");
    assert_eq!(fc["fuel_density"]["units"], "g/l");
    let speeds = values(fc, "speed_breakpoints");
    let fuel = rows(fc, "fuel_map");
    let drag: Vec<f64> = values(fc, "closed_throttle_torque")
        .iter()
        .map(|t| t.abs())
        .collect();
    let mut e = json!({
        "type": "tabulated_engine",
        "speed_breakpoints_rad_s": speeds,
        "torque_breakpoints_nm": values(fc, "torque_breakpoints"),
        "fuel_map_g_s": fuel,
        "wot_torque_nm": values(fc, "max_torque"),
        "drag_torque_nm": drag,
        "inertia_kg_m2": scalar(fc, "inertia"),
        "lhv_j_g": scalar(fc, "fuel_lhv"),
        "fuel_density_kg_l": scalar(fc, "fuel_density") / 1000.0,
        "idle_speed_rad_s": speeds[0],
    });
    if with_idle_fuel {
        e["idle_fuel_g_s"] = json!(fuel[0][0]);
    }
    e
}

/// `tabulated_motor` JSON from an ADVISOR motor file; ADVISOR gives no DC voltage, so the
/// caller names one (the battery's nominal voltage).
pub fn motor(mc: &Value, rated_voltage_v: f64) -> Value {
    assert_eq!(mc["speed_breakpoints"]["units"], "rad/s");
    assert_eq!(mc["torque_breakpoints"]["units"], "N*m");
    let gen: Vec<f64> = values(mc, "max_gen_torque")
        .iter()
        .map(|t| t.abs())
        .collect();
    json!({
        "type": "tabulated_motor",
        "speed_breakpoints_rad_s": values(mc, "speed_breakpoints"),
        "torque_breakpoints_nm": values(mc, "torque_breakpoints"),
        "efficiency_map": rows(mc, "efficiency_map"),
        "max_torque_nm": values(mc, "max_torque"),
        "max_generating_torque_nm": gen,
        "inertia_kg_m2": scalar(mc, "inertia"),
        "rated_voltage_v": rated_voltage_v,
    })
}
