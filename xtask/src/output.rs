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
    let slots: Vec<&str> = points
        .first()
        .map(|p| p.machines.as_slice().iter().map(|m| m.slot).collect())
        .unwrap_or_default();
    let mut out = format!("{}\n", drivetrain::trajectory_header(&slots));
    for (k, p) in points.iter().enumerate() {
        let soc_end = soc.get(k + 1).copied().unwrap_or(f64::NAN);
        out.push_str(&drivetrain::trajectory_row(
            k,
            cycle.step(k).speed_m_s,
            p,
            p.mode.name(),
            soc_end,
            &slots,
        ));
        out.push('\n');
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
