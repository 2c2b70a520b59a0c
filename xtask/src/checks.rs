//! Last checks on every result before it is printed or written: no number may be NaN or
//! infinite (an error that names where it arose), and l/100 km over no distance is said to
//! be undefined rather than printed as a number.

use serde::Serialize;
use serde_json::Value;

/// Below this distance (km) a consumption per distance means nothing.
pub const MIN_DISTANCE_KM: f64 = 0.001;

/// The JSON path of the first number in `v` that was not finite (serde writes those as
/// `null`; our results hold no other nulls).
fn first_null(v: &Value, path: &str) -> Option<String> {
    match v {
        Value::Null => Some(if path.is_empty() {
            "(top)".into()
        } else {
            path.into()
        }),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, x)| first_null(x, &format!("{path}[{i}]"))),
        Value::Object(m) => m.iter().find_map(|(k, x)| {
            let p = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            first_null(x, &p)
        }),
        _ => None,
    }
}

/// Serializes `result`, refusing it if any number in it is NaN or infinite.
pub fn finite<T: Serialize>(what: &str, result: &T) -> Result<Value, String> {
    let v = serde_json::to_value(result).map_err(|e| e.to_string())?;
    match first_null(&v, "") {
        None => Ok(v),
        Some(p) => Err(non_finite(what, &p)),
    }
}

fn non_finite(what: &str, place: &str) -> String {
    format!(
        "{what}: {place} is not a finite number (NaN or infinite): some input lies beyond \
         what the models can compute; check the vehicle's values against their ranges"
    )
}

/// The first step whose operating point holds a number that is not finite.
pub fn finite_points(what: &str, points: &[drivetrain::OperatingPoint]) -> Result<(), String> {
    for (k, p) in points.iter().enumerate() {
        let v = serde_json::to_value(p).map_err(|e| e.to_string())?;
        if let Some(field) = first_null(&v, "") {
            return Err(non_finite(what, &format!("t = {k} s: {field}")));
        }
    }
    Ok(())
}

/// `x` l/100 km as text, or "l/100 km undefined" when the trace drives no distance.
pub fn per_100km(x: f64, distance_km: f64, decimals: usize) -> String {
    if distance_km < MIN_DISTANCE_KM {
        "l/100km undefined (no distance driven)".into()
    } else {
        format!("{x:.decimals$} l/100km")
    }
}

/// For JSON output over no distance: every `*_l_per_100km` field becomes `null` (undefined,
/// not zero), and stderr says so.
pub fn undefined_per_distance(v: &mut Value, distance_km: f64) {
    fn clear(v: &mut Value) {
        match v {
            Value::Object(m) => {
                for (k, x) in m.iter_mut() {
                    if k.ends_with("l_per_100km") {
                        *x = Value::Null;
                    } else {
                        clear(x);
                    }
                }
            }
            Value::Array(items) => items.iter_mut().for_each(clear),
            _ => {}
        }
    }
    if distance_km < MIN_DISTANCE_KM {
        clear(v);
        eprintln!("note: the trace drives no distance: l/100 km is undefined (null in the JSON)");
    }
}
