//! Writing results: atomically (temporary file, then rename) so no half file is left behind.

use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let res = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    if let Err(e) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(format!("{}: cannot write: {e}", path.display()));
    }
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: cannot write: {e}", path.display()))
}

/// Per-step CSV of operating points (the same columns for simulate and optimize).
pub fn trajectory_csv(
    cycle: &cycles::Cycle,
    points: &[drivetrain::OperatingPoint],
    soc: &[f64],
) -> Vec<u8> {
    let mut out = String::from("time_s,speed_m_s,wheel_w,gear,clutch,mode,engine_speed_rad_s,engine_torque_nm,engine_w,fuel_g_s,motor_speed_rad_s,motor_torque_nm,motor_w,motor_efficiency,battery_terminal_w,battery_internal_w,soc,friction_brake_w\n");
    for (k, p) in points.iter().enumerate() {
        let s = cycle.step(k);
        let clutch = match p.clutch {
            drivetrain::ClutchState::Open => "open",
            drivetrain::ClutchState::Slipping => "slipping",
            _ => "closed",
        };
        out.push_str(&format!(
            "{k},{},{},{},{clutch},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            s.speed_m_s,
            p.wheel_w,
            p.gear,
            p.mode.name(),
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
            soc.get(k + 1).copied().unwrap_or(f64::NAN),
            p.friction_brake_w
        ));
    }
    out.into_bytes()
}

/// Writes one line to stdout. If stdout is closed (a pipe into `head`), the process exits
/// quietly with success, as command-line tools do.
pub fn say(line: &str) {
    let mut out = std::io::stdout().lock();
    if writeln!(out, "{line}").and_then(|()| out.flush()).is_err() {
        std::process::exit(0);
    }
}
