//! The per-step CSV of a forward run: the optimiser's columns, the mode column marking
//! fallbacks, plus the mode the controller meant and the fallback taken.

use crate::simulate::RuleRun;
use std::fmt::Write as _;

/// The optimiser's per-step columns (`cargo xtask optimize --trajectory`), in its order,
/// with `mode` written as [`RuleRun::mode_labels`] (e.g. `E!soc_window`), then two more:
/// `intended_mode` and `fallback` (empty when none).
pub fn trajectory_csv(run: &RuleRun) -> String {
    let mut out = String::from("time_s,speed_m_s,wheel_w,gear,clutch,mode,engine_speed_rad_s,engine_torque_nm,engine_w,fuel_g_s,motor_speed_rad_s,motor_torque_nm,motor_w,motor_efficiency,battery_terminal_w,battery_internal_w,soc,friction_brake_w,intended_mode,fallback\n");
    let labels = run.mode_labels();
    for (k, p) in run.points.iter().enumerate() {
        let clutch = match p.clutch {
            drivetrain::ClutchState::Open => "open",
            drivetrain::ClutchState::Slipping => "slipping",
            _ => "closed",
        };
        let note = run.notes.get(k);
        let _ = writeln!(
            out,
            "{k},{},{},{},{clutch},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            run.speed_m_s.get(k).copied().unwrap_or(f64::NAN),
            p.wheel_w,
            p.gear,
            labels[k],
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
            run.soc.get(k + 1).copied().unwrap_or(f64::NAN),
            p.friction_brake_w,
            note.map_or("", |n| n.intended.name()),
            note.and_then(|n| n.fallback).map_or("", |f| f.name()),
        );
    }
    out
}
