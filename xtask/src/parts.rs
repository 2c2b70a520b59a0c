//! `cargo xtask kinds --parts`: the component library shipped in the binary, one line per
//! part (kind and key ratings), for use as `{"part": "advisor/NAME"}` in a vehicle file.

use components::{Battery, Engine, InternalResistanceBattery, TabulatedMotor};
use serde_json::{json, Value};

/// One part: role, kind and a summary of its ratings.
fn summary(text: &str) -> Result<(String, String, String), String> {
    let v: Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let tag = v["type"].as_str().unwrap_or_default().to_string();
    let rpm = |w: f64| w * 30.0 / std::f64::consts::PI;
    // The concrete types deserialize without their tag.
    let mut fields = v.clone();
    fields.as_object_mut().map(|o| o.remove("type"));
    let (role, what) = match tag.as_str() {
        "tabulated_engine" => {
            let e: Box<dyn Engine> =
                serde_json::from_value(v.clone()).map_err(|e| e.to_string())?;
            let m = e.map().map_err(|e| e.to_string())?;
            let peak = v["wot_torque_nm"]
                .as_array()
                .map(|a| a.iter().filter_map(Value::as_f64).fold(0.0, f64::max))
                .unwrap_or_default();
            let disp = v["displacement_l"]
                .as_f64()
                .map(|d| format!("{d} l, "))
                .unwrap_or_default();
            let fuel = v["fuel_density_kg_l"].as_f64().unwrap_or_default();
            (
                "engine",
                format!(
                    "{disp}{:.1} kW, {:.0} N·m peak, {:.0}-{:.0} rpm, fuel {fuel} kg/l",
                    m.max_power_w() / 1000.0,
                    peak,
                    rpm(m.min_speed_rad_s()),
                    rpm(m.max_speed_rad_s()),
                ),
            )
        }
        "tabulated_motor" => {
            let m: TabulatedMotor = serde_json::from_value(fields).map_err(|e| e.to_string())?;
            let top = m.max_torque_nm.iter().copied().fold(0.0, f64::max);
            let w = m
                .speed_breakpoints_rad_s
                .last()
                .copied()
                .unwrap_or_default();
            (
                "motor",
                format!(
                    "{:.1} kW peak, {top:.0} N·m, to {:.0} rpm, rated {} V",
                    m.peak_power_w() / 1000.0,
                    rpm(w),
                    m.rated_voltage_v,
                ),
            )
        }
        "internal_resistance_battery" => {
            let b: InternalResistanceBattery =
                serde_json::from_value(fields).map_err(|e| e.to_string())?;
            let model = b.model().map_err(|e| e.to_string())?;
            ("battery", format!(
                "one module: {:.2} V at SOC 0.5, {} Ah, {:.0} Wh, {:.0} / {:.0} W discharge / charge",
                model.voc_v.eval(0.5),
                b.capacity_ah,
                model.energy_capacity_j / 3600.0,
                b.max_discharge_power_w,
                b.max_charge_power_w,
            ))
        }
        "tabulated_cvt" => {
            let t: Box<dyn components::Transmission> =
                serde_json::from_value(v.clone()).map_err(|e| e.to_string())?;
            t.validate().map_err(|e| e.to_string())?;
            let range = match t.ratios() {
                components::Ratios::Continuous { min, max } => format!("ratio {min}-{max}"),
                components::Ratios::Discrete(g) => format!("{} gears", g.len()),
                components::Ratios::Planetary {
                    ring_teeth,
                    sun_teeth,
                    ..
                } => format!("{ring_teeth}/{sun_teeth} teeth"),
            };
            (
                "transmission",
                format!(
                    "measured efficiency map, {range}, final drive {}",
                    t.final_drive_ratio()
                ),
            )
        }
        other => ("?", format!("kind {other}")),
    };
    Ok((role.to_string(), tag, what))
}

/// `kinds --parts [--json]`.
pub fn parts(as_json: bool) -> Result<(), String> {
    let mut rows = Vec::new();
    for (name, text) in drivetrain::LIBRARY {
        let (role, tag, what) = summary(text).map_err(|e| format!("library part {name}: {e}"))?;
        rows.push((name.to_string(), role, tag, what));
    }
    if as_json {
        let list: Vec<Value> = rows
            .iter()
            .map(|(n, r, t, w)| json!({"part": n, "role": r, "type": t, "summary": w}))
            .collect();
        say!(
            "{}",
            serde_json::to_string_pretty(&list).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    let wn = rows.iter().map(|r| r.0.len()).max().unwrap_or(4);
    let wt = rows.iter().map(|r| r.2.len()).max().unwrap_or(4);
    for (n, r, t, w) in &rows {
        say!("{n:<wn$}  {r:<7}  {t:<wt$}  {w}");
    }
    say!("");
    say!("In a vehicle file: \"engine\": {{\"part\": \"advisor/FC_PRIUS_JPN\"}}, optionally with \"scale\" ({{\"displacement_l\": x}}, {{\"rated_power_w\": P}}, {{\"modules\": n}}) and \"set\" (fields to override); each part's \"source\" names its origin (data/advisor/LICENSE-ADVISOR.txt).");
    Ok(())
}
