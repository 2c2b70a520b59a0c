//! The per-step CSV of a run, the same bytes for `--trajectory` files and the Python
//! package's `trajectory` columns.

/// Per-step CSV of operating points (the same columns for simulate and optimize): `soc` at
/// every sample (steps + 1; NaN where there is no battery).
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
