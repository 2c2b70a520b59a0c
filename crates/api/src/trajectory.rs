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

/// The trajectory CSV of a mode run: the one-state columns, then `engine_on` (0/1) and
/// `gear_state` (the held gear; 0 without a gear state).
pub fn mode_csv(r: &problem::ModeRun) -> Vec<u8> {
    let base = trajectory_csv(&r.run.problem.cycle, &r.run.points, Some(&r.run.soc));
    let text = String::from_utf8_lossy(&base);
    let mut out = String::with_capacity(base.len() + 16 * r.gear_state.len());
    for (i, line) in text.lines().enumerate() {
        out.push_str(line);
        match i.checked_sub(1) {
            None => out.push_str(",engine_on,gear_state"),
            Some(k) => out.push_str(&format!(
                ",{},{}",
                u8::from(r.engine_on[k]),
                r.gear_state[k]
            )),
        }
        out.push('\n');
    }
    out.into_bytes()
}
