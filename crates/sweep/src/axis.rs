//! An axis's values (a list or a range) and what one value does to the vehicle's JSON.

use crate::file::{Axis, Op, Range};
use crate::scale;
use interp::Shown;
use serde_json::Value;

/// Most values one axis may have.
pub const MAX_AXIS_VALUES: usize = 100_000;

/// The values of an axis in the full grid: its list, or its range expanded.
pub fn values(a: &Axis) -> Result<Vec<f64>, String> {
    let v = match (&a.values, &a.range) {
        (Some(v), None) => v.clone(),
        (None, Some(r)) => expand(r)?,
        (Some(_), Some(_)) => return Err("give `values` or `range`, not both".into()),
        (None, None) => return Err("needs `values` or `range` (or a `designs` list)".into()),
    };
    if v.is_empty() {
        return Err("has no values".into());
    }
    if v.len() > MAX_AXIS_VALUES {
        return Err(format!(
            "{} values; at most {MAX_AXIS_VALUES} are allowed",
            v.len()
        ));
    }
    let mut seen = std::collections::HashMap::new();
    for (i, x) in v.iter().enumerate() {
        check_value(a, *x).map_err(|e| format!("values[{i}] = {}: {e}", Shown(*x)))?;
        // A repeated value repeats every design it is in: rows twice, time twice.
        if let Some(j) = seen.insert(key(*x), i) {
            return Err(format!(
                "values[{i}] = {} repeats values[{j}]: each value once",
                Shown(*x)
            ));
        }
    }
    Ok(v)
}

/// The bits of `x` with -0 as 0: equal values, equal keys.
pub(crate) fn key(x: f64) -> u64 {
    (x + 0.0).to_bits()
}

fn expand(r: &Range) -> Result<Vec<f64>, String> {
    if !(r.from.is_finite() && r.to.is_finite()) {
        return Err(format!(
            "range: from and to must be finite, got {} and {}",
            Shown(r.from),
            Shown(r.to)
        ));
    }
    if r.to < r.from {
        return Err(format!(
            "range: to ({}) is below from ({})",
            Shown(r.to),
            Shown(r.from)
        ));
    }
    let n = match (r.step, r.count) {
        (Some(step), None) => {
            if !(step.is_finite() && step > 0.0) {
                return Err(format!(
                    "range: step must be a positive number, got {}",
                    Shown(step)
                ));
            }
            let n = (r.to - r.from) / step;
            let whole = n.round();
            if (n - whole).abs() > 1e-9 * whole.max(1.0) {
                return Err(format!(
                    "range: ({} − {}) / {} = {} is not a whole number of steps",
                    Shown(r.to),
                    Shown(r.from),
                    Shown(step),
                    Shown(n)
                ));
            }
            if whole >= MAX_AXIS_VALUES as f64 {
                return Err(format!(
                    "range: {} steps; at most {MAX_AXIS_VALUES} values are allowed",
                    Shown(whole)
                ));
            }
            whole as usize + 1
        }
        (None, Some(count)) => {
            if count == 0 || count > MAX_AXIS_VALUES {
                return Err(format!(
                    "range: count must be 1 to {MAX_AXIS_VALUES}, got {count}"
                ));
            }
            if count == 1 && r.to != r.from {
                return Err("range: count 1 needs from = to".into());
            }
            count
        }
        _ => return Err("range: give exactly one of `step` and `count`".into()),
    };
    let last = (n.max(2) - 1) as f64;
    Ok((0..n)
        .map(|i| {
            if i + 1 == n {
                r.to
            } else {
                r.from + (r.to - r.from) * i as f64 / last
            }
        })
        .collect())
}

/// Whether `x` is a value the axis's op can take at all (the vehicle's own ranges are
/// checked when it is assembled).
pub fn check_value(a: &Axis, x: f64) -> Result<(), String> {
    if !x.is_finite() {
        return Err("not a finite number".into());
    }
    match a.op {
        Op::Set => Ok(()),
        Op::Scale | Op::MotorPower if x <= 0.0 => Err("must be above 0".into()),
        Op::Scale | Op::MotorPower => Ok(()),
        Op::BatteryModules if x < 1.0 || x.fract() != 0.0 || x > 10_000.0 => {
            Err("a module count must be a whole number from 1 to 10000".into())
        }
        Op::BatteryModules => Ok(()),
    }
}

/// The object or number at `path`, or an error naming how far the path got.
fn at<'v>(vehicle: &'v mut Value, path: &str) -> Result<&'v mut Value, String> {
    if !path.starts_with('/') {
        return Err(format!(
            "path `{path}` is not a JSON Pointer (it starts with `/`, e.g. /body/mass_kg)"
        ));
    }
    if vehicle.pointer(path).is_none() {
        let parts: Vec<&str> = path[1..].split('/').collect();
        let mut node = &*vehicle;
        let mut reached = String::new();
        for p in &parts {
            match node.get(*p).or_else(|| node.get(p.parse::<usize>().ok()?)) {
                Some(next) => {
                    node = next;
                    reached.push('/');
                    reached.push_str(p);
                }
                None => break,
            }
        }
        let has = match node {
            Value::Object(m) => format!(
                "; {} has: {}",
                if reached.is_empty() { "/" } else { &reached },
                m.keys().cloned().collect::<Vec<_>>().join(", ")
            ),
            Value::String(s) => format!("; {reached} is the string `{s}`"),
            _ => String::new(),
        };
        return Err(format!("path {path} is not in the vehicle{has}"));
    }
    vehicle
        .pointer_mut(path)
        .ok_or_else(|| format!("path {path} is not in the vehicle"))
}

/// The value of the axis that means "as the base vehicle is", which `added_mass_kg_per_unit`
/// counts from.
pub fn base_value(a: &Axis, base: &Value) -> Result<f64, String> {
    let mut v = base.clone();
    let node = at(&mut v, &a.path)?;
    match a.op {
        Op::Set => node
            .as_f64()
            .ok_or_else(|| format!("{} is not a number, which `set` needs", a.path)),
        Op::Scale => Ok(1.0),
        Op::MotorPower => scale::motor_rated_power_w(
            node.as_object()
                .ok_or_else(|| format!("{} is not a motor object", a.path))?,
        ),
        Op::BatteryModules => a
            .base_modules
            .map(f64::from)
            .ok_or_else(|| "battery_modules needs `base_modules`".into()),
    }
}

/// Applies value `x` of axis `a` to `vehicle`; returns the body mass it adds (kg).
pub fn apply(a: &Axis, x: f64, base_x: f64, vehicle: &mut Value) -> Result<f64, String> {
    check_value(a, x)?;
    let node = at(vehicle, &a.path)?;
    let k = match a.op {
        Op::Set => {
            if !node.is_number() {
                return Err(format!("{} is not a number, which `set` needs", a.path));
            }
            *node = Value::from(x);
            x / base_x
        }
        Op::Scale => {
            scale::scale_value(node, x).map_err(|e| format!("{}: {e}", a.path))?;
            x
        }
        Op::MotorPower => {
            let obj = node
                .as_object_mut()
                .ok_or_else(|| format!("{} is not a motor object", a.path))?;
            scale::motor(obj, x)?
        }
        Op::BatteryModules => {
            let base = a
                .base_modules
                .ok_or("battery_modules needs `base_modules`")?;
            let obj = node
                .as_object_mut()
                .ok_or_else(|| format!("{} is not a battery object", a.path))?;
            // check_value made x a whole number in 1..=10000.
            scale::battery(obj, base, x as u32)?
        }
    };
    for p in &a.scale_also {
        if !k.is_finite() {
            return Err(format!(
                "scale_also: the factor x / base = {x} / {base_x} is not finite"
            ));
        }
        let node = at(vehicle, p).map_err(|e| format!("scale_also: {e}"))?;
        scale::scale_value(node, k).map_err(|e| format!("scale_also: {p}: {e}"))?;
    }
    let Some(per_unit) = a.added_mass_kg_per_unit else {
        return Ok(0.0);
    };
    if !per_unit.is_finite() {
        return Err(format!(
            "added_mass_kg_per_unit must be finite, got {}",
            Shown(per_unit)
        ));
    }
    let added = (x - base_x) * per_unit;
    let mass = at(vehicle, "/body/mass_kg")?;
    let m = mass.as_f64().ok_or("/body/mass_kg is not a number")?;
    *mass = Value::from(m + added);
    Ok(added)
}
