//! The report's figures built from runs: power and torque split, SOC, engine and motor maps,
//! and the power of each source during a full-throttle run.

use crate::colour_map::{map, MapGrid};
use crate::figures::{chart, chart_svg, Series};
use hybrid_ems::AccelRun;
use hybrid_ems::{OperatingPoint, Powertrain};
use std::path::Path;

/// P_ice and P_em against the drive power at the gearbox input (thesis appendix I).
pub fn power_split(
    dir: &Path,
    file: &str,
    title: &str,
    points: &[OperatingPoint],
) -> Result<(), String> {
    let moving: Vec<&OperatingPoint> = points.iter().filter(|p| p.wheel_w != 0.0).collect();
    let ice = moving
        .iter()
        .map(|p| (p.shaft_demand_w / 1e3, p.engine_w / 1e3))
        .collect();
    let em = moving
        .iter()
        .map(|p| (p.shaft_demand_w / 1e3, p.motor().mech_w / 1e3))
        .collect();
    chart(
        &dir.join(file),
        title,
        "drive power at the gearbox input [kW]",
        "power [kW]",
        &[
            Series::dots("engine P_ice", ice),
            Series::dots("motor P_em", em),
        ],
    )
}

/// Engine and motor torque against the drive torque at the gearbox input.
pub fn torque_split(
    dir: &Path,
    file: &str,
    title: &str,
    points: &[OperatingPoint],
) -> Result<(), String> {
    let moving: Vec<&OperatingPoint> = points
        .iter()
        .filter(|p| p.wheel_w != 0.0 && p.motor().speed_rad_s > 0.0)
        .collect();
    let drive = |p: &OperatingPoint| p.shaft_demand_w / p.motor().speed_rad_s;
    let ice = moving
        .iter()
        .map(|p| (drive(p), p.engine_torque_nm))
        .collect();
    let em = moving
        .iter()
        .map(|p| (drive(p), p.motor().torque_nm))
        .collect();
    chart(
        &dir.join(file),
        title,
        "drive torque at the gearbox input [N·m]",
        "torque [N·m]",
        &[
            Series::dots("engine T_ice", ice),
            Series::dots("motor T_em", em),
        ],
    )
}

/// SOC over time, several traces.
pub fn soc(dir: &Path, file: &str, title: &str, traces: &[(&str, &[f64])]) -> Result<(), String> {
    let series: Vec<Series> = traces
        .iter()
        .map(|(n, s)| {
            Series::line(
                n,
                s.iter().enumerate().map(|(k, v)| (k as f64, *v)).collect(),
            )
        })
        .collect();
    chart(&dir.join(file), title, "time [s]", "SOC [-]", &series)
}

/// Engine operating points over its BSFC map, with WOT and OOL.
pub fn engine_map(
    dir: &Path,
    file: &str,
    title: &str,
    car: &Powertrain,
    points: &[OperatingPoint],
) -> Result<(), String> {
    let e = car.engine();
    let (lo, hi) = (e.min_speed_rad_s(), e.max_speed_rad_s());
    let t_top = (0..=100)
        .map(|i| e.wot_nm.eval(lo + (hi - lo) * f64::from(i) / 100.0))
        .fold(0.0, f64::max);
    // Plotted in rpm, as engine maps are read; the model works in rad/s.
    let grid = MapGrid::sample(
        (rpm(lo), rpm(hi)),
        (0.0, t_top),
        60,
        (230.0, 600.0),
        |n, t| e.bsfc_g_kwh(rad_s(n), t).ok().filter(|b| b.is_finite()),
    )
    .with_levels(
        &[260.0, 270.0, 280.0, 300.0, 330.0, 370.0, 450.0, 600.0],
        "BSFC [g/kWh]",
        |v| format!("{v:.0}"),
    );
    let wot: Vec<(f64, f64)> = (0..=100)
        .map(|i| lo + (hi - lo) * f64::from(i) / 100.0)
        .map(|w| (rpm(w), e.wot_nm.eval(w)))
        .collect();
    let ool: Vec<(f64, f64)> = car
        .ool()
        .points()
        .iter()
        .filter(|p| p.power_w > 0.0)
        .map(|p| (rpm(p.speed_rad_s), p.torque_nm))
        .collect();
    let ops: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.engine_w > 0.0)
        .map(|p| (rpm(p.engine_speed_rad_s), p.engine_torque_nm))
        .collect();
    map(
        &dir.join(file),
        title,
        "engine speed [rpm]",
        "engine torque [N·m]",
        &grid,
        &[
            Series::line("WOT", wot),
            Series::line("OOL", ool),
            Series::dots("operating points", ops),
        ],
    )
}

/// Motor operating points over its efficiency map.
pub fn motor_map(
    dir: &Path,
    file: &str,
    title: &str,
    car: &Powertrain,
    points: &[OperatingPoint],
) -> Result<(), String> {
    let Some(m) = car.motor() else { return Ok(()) };
    let w_max = 400.0_f64.min(m.max_speed_rad_s());
    let t_max = m.max_torque_nm.eval(0.0);
    let grid = MapGrid::sample(
        (0.0, rpm(w_max)),
        (-t_max, t_max),
        60,
        (0.95, 0.6),
        |n, t| m.efficiency(rad_s(n), t).ok(),
    )
    .with_levels(&[0.7, 0.8, 0.85, 0.88, 0.9, 0.92], "efficiency [-]", |v| {
        format!("{v:.2}")
    });
    let ops: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.motor().mech_w.abs() > hybrid_ems::MODE_ZERO_W)
        .map(|p| (rpm(p.motor().speed_rad_s), p.motor().torque_nm))
        .collect();
    map(
        &dir.join(file),
        title,
        "motor speed [rpm]",
        "motor torque [N·m] (negative: generating)",
        &grid,
        &[Series::dots("operating points", ops)],
    )
}

fn rpm(w_rad_s: f64) -> f64 {
    w_rad_s * 30.0 / std::f64::consts::PI
}

fn rad_s(n_rpm: f64) -> f64 {
    n_rpm * std::f64::consts::PI / 30.0
}

/// A curve of results, e.g. fuel against η_s or against the grid step.
pub fn curve(
    dir: &Path,
    file: &str,
    title: &str,
    x: &str,
    y: &str,
    series: Vec<Series>,
) -> Result<(), String> {
    chart(&dir.join(file), title, x, y, &series)
}

/// The power of each source against wheel speed (the paper's figure 11), as SVG text.
pub fn power_figure(run: &AccelRun, title: &str) -> Result<String, String> {
    let kw = |f: &dyn Fn(&hybrid_ems::AccelStep) -> f64| -> Vec<(f64, f64)> {
        run.steps
            .iter()
            .map(|s| (s.mean_speed_m_s, f(s) / 1e3))
            .collect()
    };
    let mut series = vec![
        Series::line("wheels", kw(&|s| s.wheel_w)),
        Series::line("engine", kw(&|s| s.engine_w)),
    ];
    for (i, slot) in run.machine_slots.iter().enumerate() {
        let pts = kw(&|s| s.machines.get(i).map_or(f64::NAN, |m| m.mech_w));
        series.push(Series::line(slot, pts));
    }
    if !run.machine_slots.is_empty() {
        series.push(Series::line(
            "battery (terminals, discharging > 0)",
            kw(&|s| -s.battery_terminal_w),
        ));
    }
    chart_svg(title, "wheel speed [m/s]", "power [kW]", &series)
}
