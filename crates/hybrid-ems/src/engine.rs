//! `engine`: facts of a vehicle's engine map that SPEC §1 quotes: idle fuel, the best
//! efficiency and where it lies, the maximum power, the fuel on the optimal operating line.

use crate::settings::wrap;
use crate::{Context, Result, Vehicle};
use serde::Serialize;
use serde_json::{Map, Value};

/// The engine's facts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EngineFacts {
    /// Idle fuel flow (g/s).
    pub idle_fuel_g_s: f64,
    /// Idle speed (rad/s).
    pub idle_speed_rad_s: f64,
    /// Best efficiency over a grid of 301 speeds x 300 torques up to full load.
    pub max_efficiency: f64,
    /// Its speed (rad/s).
    pub max_efficiency_speed_rad_s: f64,
    /// Its torque (N·m).
    pub max_efficiency_torque_nm: f64,
    /// Maximum power (W).
    pub max_power_w: f64,
    /// The speed on the optimal operating line at 10 kW (rad/s).
    pub ool_10kw_speed_rad_s: f64,
    /// The fuel flow there (g/s).
    pub ool_10kw_fuel_g_s: f64,
}

/// The facts, their JSON with its `settings` (`engine --json`) and the text line.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineOutcome {
    /// The facts.
    pub facts: EngineFacts,
    /// The JSON with its settings.
    pub result: Value,
    /// The text result.
    pub report: String,
}

/// The engine facts of `vehicle`.
pub fn engine_facts(vehicle: &Vehicle, ctx: &Context<'_>) -> Result<EngineOutcome> {
    let car = vehicle.powertrain();
    let e = car.engine();
    let (lo, hi) = (e.min_speed_rad_s(), e.max_speed_rad_s());
    let mut best = (0.0, 0.0, 0.0);
    for i in 0..=300 {
        let w = lo + (hi - lo) * f64::from(i) / 300.0;
        let wot = e.max_torque_nm(w).unwrap_or(0.0);
        for j in 1..=300 {
            let t = wot * f64::from(j) / 300.0;
            if let Ok(eta) = e.efficiency(w, t) {
                if eta > best.0 {
                    best = (eta, w, t);
                }
            }
        }
    }
    let ool_at = |p: f64| {
        let w = car.ool().speed_for_power(p);
        (w, e.fuel_rate_g_s(w, p / w).unwrap_or(f64::NAN))
    };
    let (w10, f10) = ool_at(10_000.0);
    let facts = EngineFacts {
        idle_fuel_g_s: e.idle_fuel_g_s,
        idle_speed_rad_s: e.idle_speed_rad_s,
        max_efficiency: best.0,
        max_efficiency_speed_rad_s: best.1,
        max_efficiency_torque_nm: best.2,
        max_power_w: e.max_power_w(),
        ool_10kw_speed_rad_s: w10,
        ool_10kw_fuel_g_s: f10,
    };
    let mut s = Map::new();
    s.insert("command".into(), "engine".into());
    s.insert("vehicle".into(), vehicle.source().clone());
    s.insert(
        "search_grid".into(),
        "301 speeds x 300 torques up to WOT".into(),
    );
    s.insert("program".into(), ctx.program().record());
    let rpm = |w: f64| w * 30.0 / std::f64::consts::PI;
    let report = format!("idle {:.4} g/s at {:.0} rpm; best efficiency {:.3} at {:.0} rpm, {:.1} N·m; max power {:.1} kW; OOL at 10 kW: {:.0} rpm, {:.3} g/s",
        e.idle_fuel_g_s, rpm(e.idle_speed_rad_s), best.0, rpm(best.1), best.2, e.max_power_w() / 1e3, rpm(w10), f10);
    Ok(EngineOutcome {
        result: wrap(&facts, s)?,
        facts,
        report,
    })
}
