//! Physical re-sizing of parts as JSON: a motor re-rated at equal speed range, a battery of
//! more or fewer modules in series. They work on the part's JSON object so the normal
//! loader assembles and validates the result, whatever vehicle holds the part.

use serde_json::{Map, Value};

/// Multiplies the number, or every number of a (nested) array, in `obj[key]`; an absent
/// key is left alone when `optional`.
fn mul(obj: &mut Map<String, Value>, key: &str, k: f64, optional: bool) -> Result<(), String> {
    match obj.get_mut(key) {
        Some(v) => mul_value(v, k).map_err(|e| format!("{key}: {e}")),
        None if optional => Ok(()),
        None => Err(format!("has no `{key}`")),
    }
}

fn mul_value(v: &mut Value, k: f64) -> Result<(), String> {
    match v {
        Value::Number(n) => {
            let x = n.as_f64().ok_or("not a number")? * k;
            *v = Value::from(x);
            Ok(())
        }
        Value::Array(items) => items.iter_mut().try_for_each(|x| mul_value(x, k)),
        Value::Null => Ok(()),
        _ => Err("not a number or an array of numbers".into()),
    }
}

/// Multiplies the number or numbers at `v` by `k` (the `scale` op).
pub fn scale_value(v: &mut Value, k: f64) -> Result<(), String> {
    mul_value(v, k)
}

fn kind(obj: &Map<String, Value>) -> &str {
    obj.get("type")
        .and_then(Value::as_str)
        .unwrap_or("(no type)")
}

/// The rated (mechanical) power of a motor object, W: `max_power_w`, or for a tabulated
/// motor without it the most its torque curve gives.
pub fn motor_rated_power_w(obj: &Map<String, Value>) -> Result<f64, String> {
    if let Some(p) = obj.get("max_power_w").and_then(Value::as_f64) {
        return Ok(p);
    }
    let nums = |key: &str| -> Option<Vec<f64>> {
        obj.get(key)?
            .as_array()?
            .iter()
            .map(Value::as_f64)
            .collect::<Option<Vec<_>>>()
    };
    match (nums("speed_breakpoints_rad_s"), nums("max_torque_nm")) {
        (Some(w), Some(t)) if w.len() == t.len() && !w.is_empty() => {
            Ok(w.iter().zip(&t).map(|(w, t)| w * t).fold(0.0, f64::max))
        }
        _ => Err(format!(
            "{} has no max_power_w and no torque curve to read it from",
            kind(obj)
        )),
    }
}

/// Re-rates a motor object to `power_w` at the same speed range, the way ADVISOR's torque
/// scaling does: every torque ×k (k = new / old rated power), efficiency as a function of
/// relative torque unchanged. For the loss model that means losses ×k at k× the torque
/// (copper coefficient ÷k, iron, windage and constant ×k); inertia ×k (a machine of k× the
/// torque at equal speed has k× the active volume). Returns k.
pub fn motor(obj: &mut Map<String, Value>, power_w: f64) -> Result<f64, String> {
    let old = motor_rated_power_w(obj)?;
    if !(old.is_finite() && old > 0.0) {
        return Err(format!("the base motor's rated power is {old} W"));
    }
    let k = power_w / old;
    match kind(obj) {
        "loss_model_motor" => {
            mul(obj, "max_torque_nm", k, false)?;
            mul(obj, "max_power_w", k, false)?;
            mul(obj, "copper_loss_w_per_nm2", 1.0 / k, false)?;
            mul(obj, "iron_loss_w_per_rad_s", k, false)?;
            mul(obj, "windage_loss_w_per_rad2_s2", k, false)?;
            mul(obj, "constant_loss_w", k, false)?;
            mul(obj, "inertia_kg_m2", k, false)?;
        }
        "tabulated_motor" => {
            mul(obj, "torque_breakpoints_nm", k, false)?;
            mul(obj, "max_torque_nm", k, false)?;
            mul(obj, "max_generating_torque_nm", k, true)?;
            mul(obj, "max_power_w", k, true)?;
            mul(obj, "inertia_kg_m2", k, true)?;
        }
        other => {
            return Err(format!(
                "motor_power knows loss_model_motor and tabulated_motor, not `{other}`"
            ))
        }
    }
    Ok(k)
}

/// Rebuilds a battery object of `base` modules in series as one of `modules`: open-circuit
/// voltage, nominal voltage, both resistances, stored energy and power limits ×k (k =
/// modules / base), capacity in Ah unchanged (the same cells, more of them in series).
pub fn battery(obj: &mut Map<String, Value>, base: u32, modules: u32) -> Result<f64, String> {
    if base == 0 {
        return Err("base_modules must be at least 1".into());
    }
    let k = f64::from(modules) / f64::from(base);
    match kind(obj) {
        "internal_resistance_battery" => {
            for key in [
                "open_circuit_voltage_v",
                "discharge_resistance_ohm",
                "charge_resistance_ohm",
                "nominal_voltage_v",
                "max_discharge_power_w",
                "max_charge_power_w",
            ] {
                mul(obj, key, k, false)?;
            }
            mul(obj, "energy_capacity_j", k, true)?;
        }
        other => {
            return Err(format!(
                "battery_modules knows internal_resistance_battery, not `{other}`"
            ))
        }
    }
    Ok(k)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use serde_json::json;

    #[test]
    fn a_loss_model_motor_keeps_its_efficiency_at_equal_relative_torque() {
        let base = json!({"type": "loss_model_motor", "max_torque_nm": [62.0, 31.0],
            "max_power_w": 10000.0, "copper_loss_w_per_nm2": 0.35, "iron_loss_w_per_rad_s": 0.6,
            "windage_loss_w_per_rad2_s2": 0.0008, "constant_loss_w": 50.0, "inertia_kg_m2": 0.01});
        let mut m = base.as_object().unwrap().clone();
        let k = motor(&mut m, 25_000.0).unwrap();
        assert_relative_eq!(k, 2.5);
        let loss = |o: &Map<String, Value>, t: f64, w: f64| {
            let f = |k: &str| o[k].as_f64().unwrap();
            f("copper_loss_w_per_nm2") * t * t
                + f("iron_loss_w_per_rad_s") * w
                + f("windage_loss_w_per_rad2_s2") * w * w
                + f("constant_loss_w")
        };
        let (t, w) = (40.0, 200.0);
        let eta0 = t * w / (t * w + loss(base.as_object().unwrap(), t, w));
        let eta1 = k * t * w / (k * t * w + loss(&m, k * t, w));
        assert_relative_eq!(eta0, eta1, max_relative = 1e-12);
        assert_relative_eq!(m["max_torque_nm"][0].as_f64().unwrap(), 155.0);
    }

    #[test]
    fn a_battery_of_twice_the_modules_has_twice_the_voltage_energy_and_resistance() {
        let mut b = json!({"type": "internal_resistance_battery", "open_circuit_voltage_v": [150.0],
            "discharge_resistance_ohm": [0.4], "charge_resistance_ohm": [0.4], "capacity_ah": 6.0,
            "nominal_voltage_v": 144.0, "energy_capacity_j": 3.1e6, "max_discharge_power_w": 1e4,
            "max_charge_power_w": 1e4});
        battery(b.as_object_mut().unwrap(), 20, 40).unwrap();
        assert_relative_eq!(b["nominal_voltage_v"].as_f64().unwrap(), 288.0);
        assert_relative_eq!(b["energy_capacity_j"].as_f64().unwrap(), 6.2e6);
        assert_relative_eq!(b["discharge_resistance_ohm"][0].as_f64().unwrap(), 0.8);
        assert_relative_eq!(b["capacity_ah"].as_f64().unwrap(), 6.0);
    }

    #[test]
    fn unknown_kinds_are_named() {
        let mut m = json!({"type": "fancy_motor", "max_power_w": 1.0});
        let e = motor(m.as_object_mut().unwrap(), 2.0).unwrap_err();
        assert!(e.contains("fancy_motor"), "{e}");
    }
}
