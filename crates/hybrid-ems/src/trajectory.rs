//! The per-step CSV of a run, the same bytes for `--trajectory` files and the Python
//! package's `trajectory` columns.

/// Per-step CSV of operating points (the same columns for simulate and optimize); `soc` at
/// every sample (`n_steps + 1`), `None` for a run without one (a conventional car, a hybrid
/// with its battery idle), whose `soc` cells are then empty.
pub fn trajectory_csv(
    cycle: &cycles::Cycle,
    points: &[drivetrain::OperatingPoint],
    soc: Option<&[f64]>,
) -> Vec<u8> {
    let slots: Vec<&str> = points
        .first()
        .map(|p| p.machines.as_slice().iter().map(|m| m.slot).collect())
        .unwrap_or_default();
    let mut out = format!("{}\n", drivetrain::trajectory_header(&slots));
    for (k, p) in points.iter().enumerate() {
        let soc_end = soc.and_then(|s| s.get(k + 1).copied());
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
