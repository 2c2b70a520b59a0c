//! The per-step CSV of a forward run: the optimiser's columns, the mode column marking
//! fallbacks, plus the mode the controller meant and the fallback taken.

use crate::drive::StepRecord;
use crate::simulate::RuleRun;
use std::fmt::Write as _;

/// The optimiser's per-step columns (`cargo xtask optimize --trajectory`), in its order,
/// with `mode` written as [`RuleRun::mode_labels`] (e.g. `E!soc_window`), then two more:
/// `intended_mode` and `fallback` (empty when none).
pub fn trajectory_csv(run: &RuleRun) -> String {
    let mut w = TrajectoryCsv::new(run.machine_slots);
    for (k, ((point, note), speed_m_s)) in run
        .points
        .iter()
        .zip(&run.notes)
        .zip(&run.speed_m_s)
        .enumerate()
    {
        w.push(&StepRecord {
            k,
            speed_m_s: *speed_m_s,
            point,
            note,
            soc_end: run.soc.get(k + 1).copied().unwrap_or(run.soc_end),
        });
    }
    w.finish()
}

/// [`trajectory_csv`] written a row at a time, as a streamed run
/// ([`simulate_streamed`](crate::simulate_streamed)) hands over its steps.
#[derive(Debug)]
pub struct TrajectoryCsv {
    slots: &'static [&'static str],
    out: String,
}

impl TrajectoryCsv {
    /// The header, for a vehicle whose machines sit in `slots`.
    pub fn new(slots: &'static [&'static str]) -> Self {
        let out = format!(
            "{},intended_mode,fallback\n",
            drivetrain::trajectory_header(slots)
        );
        Self { slots, out }
    }

    /// One step's row.
    pub fn push(&mut self, r: &StepRecord<'_>) {
        let row = drivetrain::trajectory_row(
            r.k,
            r.speed_m_s,
            r.point,
            &crate::simulate::mode_label(r.point, r.note),
            Some(r.soc_end),
            self.slots,
        );
        let _ = writeln!(
            self.out,
            "{row},{},{}",
            r.note.intended.name(),
            r.note.fallback.map_or("", |f| f.name()),
        );
    }

    /// The whole CSV.
    pub fn finish(self) -> String {
        self.out
    }
}
