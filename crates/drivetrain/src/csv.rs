//! The per-step CSV columns every trajectory file shares (optimiser, simulations, study).

use crate::demand::ClutchState;
use crate::point::OperatingPoint;

/// Column names, in order, without a line end.
pub const TRAJECTORY_HEADER: &str = "time_s,speed_m_s,wheel_w,gear,clutch,mode,engine_speed_rad_s,engine_torque_nm,engine_w,fuel_g_s,motor_speed_rad_s,motor_torque_nm,motor_w,motor_efficiency,battery_terminal_w,battery_internal_w,soc,friction_brake_w";

/// One row for step `k` (mean speed `speed_m_s`, SOC at the step's end `soc`), with the mode
/// column written as `mode` (callers may mark fallbacks in it); no line end.
pub fn trajectory_row(
    k: usize,
    speed_m_s: f64,
    p: &OperatingPoint,
    mode: &str,
    soc: f64,
) -> String {
    let clutch = match p.clutch {
        ClutchState::Open => "open",
        ClutchState::Slipping => "slipping",
        _ => "closed",
    };
    format!(
        "{k},{speed_m_s},{},{},{clutch},{mode},{},{},{},{},{},{},{},{},{},{},{soc},{}",
        p.wheel_w,
        p.gear,
        p.engine_speed_rad_s,
        p.engine_torque_nm,
        p.engine_w,
        p.fuel_g_s,
        p.motor_speed_rad_s,
        p.motor_torque_nm,
        p.motor_w,
        p.motor_efficiency,
        p.battery_terminal_w,
        p.battery_internal_w,
        p.friction_brake_w
    )
}
