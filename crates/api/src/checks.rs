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
        finite_point(what, k, p)?;
    }
    Ok(())
}

/// Step `k`'s operating point, refused if it holds a number that is not finite.
pub fn finite_point(what: &str, k: usize, p: &drivetrain::OperatingPoint) -> Result<(), String> {
    let v = serde_json::to_value(p).map_err(|e| e.to_string())?;
    match first_null(&v, "") {
        Some(field) => Err(non_finite(what, &format!("t = {k} s: {field}"))),
        None => Ok(()),
    }
}

/// `x` l/100 km as text, or "l/100 km undefined" when the trace drives no distance.
pub fn per_100km(x: f64, distance_km: f64, decimals: usize) -> String {
    if distance_km < MIN_DISTANCE_KM {
        "l/100km undefined (no distance driven)".into()
    } else {
        format!("{x:.decimals$} l/100km")
    }
}

/// The text output's line on a best-effort run: the steps the car could not follow (their
/// times, the first ten) and the energy it did not deliver, or that it followed every step.
pub fn best_effort_line(unmet_steps: &[usize], unmet_energy_j: f64) -> String {
    if unmet_steps.is_empty() {
        return "  best effort: every step followed the trace".into();
    }
    let shown: Vec<String> = unmet_steps.iter().take(10).map(|k| k.to_string()).collect();
    let more = match unmet_steps.len() {
        n if n > 10 => format!(" and {} more", n - 10),
        _ => String::new(),
    };
    format!(
        "  best effort: {} steps beyond the car (t = {}{more} s), {:.1} kJ asked of the sources but not delivered",
        unmet_steps.len(),
        shown.join(", "),
        unmet_energy_j / 1e3
    )
}

/// What is said (after `note: `) when a JSON result's consumption per distance is undefined.
pub const UNDEFINED_PER_DISTANCE: &str =
    "the trace drives no distance: l/100 km is undefined (null in the JSON)";

/// For JSON output over no distance: every `*_l_per_100km` field becomes `null` (undefined,
/// not zero), and the note to say so is returned ([`UNDEFINED_PER_DISTANCE`]; the CLI
/// prints it on stderr, the Python package warns).
#[must_use = "the note must reach the user"]
pub fn undefined_per_distance(v: &mut Value, distance_km: f64) -> Option<&'static str> {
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
    (distance_km < MIN_DISTANCE_KM).then(|| {
        clear(v);
        UNDEFINED_PER_DISTANCE
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Phase {
        fuel_g: f64,
    }
    #[derive(Serialize)]
    struct Result {
        distance_km: f64,
        phases: Vec<Phase>,
    }

    #[test]
    fn a_non_finite_number_is_an_error_naming_its_field() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let r = Result {
                distance_km: 1.0,
                phases: vec![Phase { fuel_g: 1.0 }, Phase { fuel_g: bad }],
            };
            let e = finite("simulate", &r).unwrap_err();
            assert!(
                e.starts_with("simulate: phases[1].fuel_g is not a finite number"),
                "{e}"
            );
        }
        let ok = Result {
            distance_km: 1.0,
            phases: vec![Phase { fuel_g: 2.0 }],
        };
        assert!(finite("simulate", &ok).is_ok());
    }

    #[test]
    fn consumption_over_no_distance_is_undefined() {
        assert_eq!(per_100km(4.4541, 11.0, 3), "4.454 l/100km");
        assert!(per_100km(0.0, 0.0, 2).contains("undefined"));
        let mut v = serde_json::json!({"fuel_l_per_100km": 0.0, "phases": {"a": {"fuel_corrected_l_per_100km": 1e8}}});
        assert_eq!(
            undefined_per_distance(&mut v, 0.0),
            Some(UNDEFINED_PER_DISTANCE)
        );
        assert!(
            v["fuel_l_per_100km"].is_null()
                && v["phases"]["a"]["fuel_corrected_l_per_100km"].is_null()
        );
        let mut w = serde_json::json!({"fuel_l_per_100km": 4.0});
        assert_eq!(undefined_per_distance(&mut w, 1.0), None);
        assert_eq!(w["fuel_l_per_100km"], 4.0);
    }
}
