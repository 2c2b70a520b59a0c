//! The per-step CSV columns every trajectory file shares (optimiser, simulations, study):
//! one group of columns per electric machine, named after its slot.

use crate::point::OperatingPoint;

/// Columns before the machines'.
const HEAD: &str = "time_s,speed_m_s,wheel_w,gear,clutch,mode,engine_speed_rad_s,engine_torque_nm,engine_w,fuel_g_s";
/// Each machine's columns, after its slot name and an underscore.
const MACHINE: [&str; 4] = ["speed_rad_s", "torque_nm", "w", "efficiency"];
/// Columns after the machines'.
const TAIL: &str = "battery_terminal_w,battery_internal_w,soc,friction_brake_w";

/// Column names for a vehicle whose machines sit in `slots`, in order, without a line end
/// (the IMA's, with its `motor`: `…,motor_speed_rad_s,motor_torque_nm,motor_w,motor_efficiency,…`).
pub fn trajectory_header(slots: &[&str]) -> String {
    let mut h = String::from(HEAD);
    for slot in slots {
        for c in MACHINE {
            h.push(',');
            h.push_str(slot);
            h.push('_');
            h.push_str(c);
        }
    }
    h.push(',');
    h.push_str(TAIL);
    h
}

/// One row for step `k` (mean speed `speed_m_s`, SOC at the step's end `soc`, an empty cell
/// where the run has none: no battery, or one left idle), with the mode column written as
/// `mode` (callers may mark fallbacks in it); machines in `slots` order (zeros for a slot the
/// point does not have); no line end.
pub fn trajectory_row(
    k: usize,
    speed_m_s: f64,
    p: &OperatingPoint,
    mode: &str,
    soc: Option<f64>,
    slots: &[&str],
) -> String {
    use std::fmt::Write;
    let mut row = format!(
        "{k},{speed_m_s},{},{},{},{mode},{},{},{},{}",
        p.wheel_w,
        p.gear,
        p.clutch.name(),
        p.engine_speed_rad_s,
        p.engine_torque_nm,
        p.engine_w,
        p.fuel_g_s,
    );
    for slot in slots {
        let (w, t, mech, eta) = p.machine(slot).map_or((0.0, 0.0, 0.0, 1.0), |m| {
            (m.speed_rad_s, m.torque_nm, m.mech_w, m.efficiency)
        });
        let _ = write!(row, ",{w},{t},{mech},{eta}");
    }
    let soc = soc.map(|s| s.to_string()).unwrap_or_default();
    let _ = write!(
        row,
        ",{},{},{soc},{}",
        p.battery_terminal_w, p.battery_internal_w, p.friction_brake_w
    );
    row
}
