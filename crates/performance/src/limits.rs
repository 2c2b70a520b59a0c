//! Which limits a step's point sits on: read off the point against the vehicle's parts.

use drivetrain::{OperatingPoint, Powertrain};

/// A point counts as on a limit within this share of it.
const ON_LIMIT: f64 = 1e-3;

/// The limits `p` sits on; `internal_lo_w` the most discharge the step allowed and whether
/// the SOC window (not the terminal limit) set it.
pub fn of(
    car: &Powertrain,
    p: &OperatingPoint,
    internal_lo_w: f64,
    soc_bound: bool,
) -> Vec<String> {
    let mut out = Vec::new();
    let e = car.engine();
    if p.engine_on && p.engine_w > 0.0 {
        if let Ok(t) = e.max_torque_nm(p.engine_speed_rad_s) {
            if p.engine_torque_nm >= t * (1.0 - ON_LIMIT) {
                out.push("engine full load".to_string());
            }
        }
        if p.engine_speed_rad_s >= e.max_speed_rad_s() * (1.0 - ON_LIMIT) {
            out.push("engine speed".to_string());
        }
    }
    for m in p.machines.as_slice() {
        let map = match m.slot {
            "generator" => car.generator(),
            _ => car.motor(),
        };
        let Some(map) = map else { continue };
        match map.torque_range_nm(m.speed_rad_s.abs()) {
            Ok((lo, hi)) => {
                // At negative speed (a generator turning backwards) the map reads mirrored.
                let t = if m.speed_rad_s < 0.0 {
                    -m.torque_nm
                } else {
                    m.torque_nm
                };
                if t >= hi * (1.0 - ON_LIMIT) || t <= lo * (1.0 - ON_LIMIT) {
                    out.push(format!("{} torque", m.slot));
                }
            }
            Err(_) => out.push(format!("{} speed", m.slot)),
        }
        if m.speed_rad_s.abs() >= map.max_speed_rad_s() * (1.0 - ON_LIMIT) {
            out.push(format!("{} speed", m.slot));
        }
    }
    if internal_lo_w < 0.0 && p.battery_internal_w <= internal_lo_w * (1.0 - ON_LIMIT) {
        out.push(
            if soc_bound {
                "soc window"
            } else {
                "battery power"
            }
            .to_string(),
        );
    }
    out.dedup();
    out
}
