//! The per-step CSV of a forward run: the optimiser's columns, the mode column marking
//! fallbacks, plus the mode the controller meant and the fallback taken.

use crate::simulate::RuleRun;
use std::fmt::Write as _;

/// The optimiser's per-step columns (`cargo xtask optimize --trajectory`), in its order,
/// with `mode` written as [`RuleRun::mode_labels`] (e.g. `E!soc_window`), then two more:
/// `intended_mode` and `fallback` (empty when none).
pub fn trajectory_csv(run: &RuleRun) -> String {
    let slots = run.machine_slots;
    let mut out = format!(
        "{},intended_mode,fallback\n",
        drivetrain::trajectory_header(slots)
    );
    let labels = run.mode_labels();
    for (k, (p, speed_m_s)) in run.points.iter().zip(&run.speed_m_s).enumerate() {
        let note = run.notes.get(k);
        let row = drivetrain::trajectory_row(
            k,
            *speed_m_s,
            p,
            &labels[k],
            run.soc.get(k + 1).copied(),
            slots,
        );
        let _ = writeln!(
            out,
            "{row},{},{}",
            note.map_or("", |n| n.intended.name()),
            note.and_then(|n| n.fallback).map_or("", |f| f.name()),
        );
    }
    out
}
