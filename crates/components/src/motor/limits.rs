//! Plausible ranges shared by the motor kinds: beyond them a value is a typo or a unit
//! mix-up, and the loss maps would overflow to inf or NaN instead of failing.

use crate::error::{check, FieldError};

/// Highest speed of a breakpoint (rad/s), about 29 000 rpm.
pub const MAX_SPEED_RAD_S: f64 = 3000.0;
/// Largest torque (N·m).
pub const MAX_TORQUE_NM: f64 = 10_000.0;
/// Largest power (W).
pub const MAX_POWER_W: f64 = 5e6;

/// Speed breakpoints and a torque curve over them.
pub fn check_ranges(speeds: &[f64], torques: &[f64], torque_path: &str) -> Result<(), FieldError> {
    check::all_in(
        "speed_breakpoints_rad_s",
        speeds,
        0.0,
        MAX_SPEED_RAD_S,
        "rad/s",
    )?;
    check::all_in(torque_path, torques, 0.0, MAX_TORQUE_NM, "N·m")
}

/// Rotor inertia and rated voltage.
pub fn check_inertia_voltage(inertia_kg_m2: f64, voltage_v: f64) -> Result<(), FieldError> {
    check::positive_up_to("inertia_kg_m2", inertia_kg_m2, 100.0, "kg·m²")?;
    check::positive_up_to("rated_voltage_v", voltage_v, 2000.0, "V")
}
