//! The result tables: `results.csv` (one row per design × cycle × method, every input and
//! output) and `results.jsonl` (the same rows as JSON lines).

use crate::run::Row;

/// Columns that hold timings (what differs between two runs of the same sweep).
pub const TIMING_COLUMNS: [&str; 3] = ["cost_seconds", "solve_seconds", "seconds"];

fn opt<T: std::fmt::Display>(x: Option<T>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

/// The columns after the axes and before the timings, in order.
pub const RESULT_COLUMNS: [&str; 24] = [
    "added_mass_kg",
    "mass_kg",
    "battery_energy_j",
    "motor_power_w",
    "cycle",
    "method",
    "status",
    "reason",
    "fuel_g",
    "fuel_l_per_100km",
    "fuel_corrected_g",
    "distance_km",
    "soc_start",
    "soc_end",
    "soc_min",
    "soc_max",
    "unmet_energy_j",
    "battery_power_limit_steps",
    "motor_torque_limit_steps",
    "engine_wot_steps",
    "soc_min_hit",
    "soc_max_hit",
    "fallback_steps",
    "grid_states",
];

/// The CSV header for these axes.
pub fn header(axes: &[String]) -> Vec<String> {
    let mut h = vec!["design".to_string()];
    h.extend(axes.iter().cloned());
    h.extend(RESULT_COLUMNS.iter().map(|s| (*s).to_string()));
    h.extend(TIMING_COLUMNS.iter().map(|s| (*s).to_string()));
    h
}

fn record(axes: &[String], r: &Row) -> Vec<String> {
    let mut v = vec![r.design.to_string()];
    v.extend(axes.iter().map(|a| opt(r.inputs.get(a))));
    v.extend([
        r.added_mass_kg.to_string(),
        opt(r.mass_kg),
        opt(r.battery_energy_j),
        opt(r.motor_power_w),
        r.cycle.clone(),
        r.method.clone(),
        r.status.name().to_string(),
        r.reason.clone(),
        opt(r.fuel_g),
        opt(r.fuel_l_per_100km),
        opt(r.fuel_corrected_g),
        opt(r.distance_km),
        opt(r.soc_start),
        opt(r.soc_end),
        opt(r.soc_min),
        opt(r.soc_max),
        opt(r.unmet_energy_j),
        r.limits.battery_power_steps.to_string(),
        r.limits.motor_torque_steps.to_string(),
        r.limits.engine_wot_steps.to_string(),
        r.limits.soc_min_hit.to_string(),
        r.limits.soc_max_hit.to_string(),
        opt(r.fallback_steps),
        opt(r.grid_states),
        opt(r.cost_seconds),
        opt(r.solve_seconds),
        r.seconds.to_string(),
    ]);
    v
}

/// `results.csv` of `rows` (already in design order).
pub fn csv(axes: &[String], rows: &[Row]) -> Result<Vec<u8>, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header(axes)).map_err(|e| e.to_string())?;
    for r in rows {
        w.write_record(record(axes, r)).map_err(|e| e.to_string())?;
    }
    w.into_inner().map_err(|e| e.to_string())
}

/// `results.jsonl`: one JSON object per row, with the sweep it belongs to.
pub fn jsonl(sweep: &str, fingerprint: &str, rows: &[Row]) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    for r in rows {
        let mut v = serde_json::to_value(r).map_err(|e| e.to_string())?;
        if let serde_json::Value::Object(o) = &mut v {
            o.insert("sweep".into(), sweep.into());
            o.insert("fingerprint".into(), fingerprint.into());
        }
        serde_json::to_writer(&mut out, &v).map_err(|e| e.to_string())?;
        out.push(b'\n');
    }
    Ok(out)
}

/// `csv` text with the timing columns blanked: what must agree between two runs.
pub fn without_timings(csv_text: &str) -> Result<Vec<Vec<String>>, String> {
    let mut r = csv::Reader::from_reader(csv_text.as_bytes());
    let head = r.headers().map_err(|e| e.to_string())?.clone();
    let skip: Vec<bool> = head.iter().map(|h| TIMING_COLUMNS.contains(&h)).collect();
    let mut out = vec![head.iter().map(str::to_string).collect()];
    for rec in r.records() {
        let rec = rec.map_err(|e| e.to_string())?;
        out.push(
            rec.iter()
                .zip(&skip)
                .map(|(c, s)| if *s { String::new() } else { c.to_string() })
                .collect(),
        );
    }
    Ok(out)
}
