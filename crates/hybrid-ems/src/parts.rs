//! The component library shipped in the binary: one entry per part (kind and key ratings),
//! for use as `{"part": "advisor/NAME"}` in a vehicle file (`kinds --parts`).

use crate::{Error, Result};
use components::{Battery, Engine, InternalResistanceBattery, TabulatedMotor};
use serde_json::Value;

/// One part of the library.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LibraryPart {
    /// Its name in a vehicle file (`advisor/FC_PRIUS_JPN`).
    pub part: String,
    /// Its role (`engine`, `motor`, `battery`, `transmission`).
    pub role: String,
    /// Its kind's `"type"` tag.
    pub kind: String,
    /// Its key ratings in words.
    pub summary: String,
}

/// Every part of the library with its ratings; a part that does not load is an error (the
/// library is tested whole).
pub fn library_parts() -> Result<Vec<LibraryPart>> {
    drivetrain::LIBRARY
        .iter()
        .map(|(name, text)| {
            let (role, kind, summary) =
                summary(text).map_err(|e| Error::Internal(format!("library part {name}: {e}")))?;
            Ok(LibraryPart {
                part: (*name).to_string(),
                role,
                kind,
                summary,
            })
        })
        .collect()
}

/// One part: role, kind and a summary of its ratings.
fn summary(text: &str) -> std::result::Result<(String, String, String), String> {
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
