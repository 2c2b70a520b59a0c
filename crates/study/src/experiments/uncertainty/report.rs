//! The uncertainty section: its table, the gap notes from the measured spans, one tornado chart
//! per chapter.

use super::super::Ctx;
use super::factors::{Factor, Levels};
use super::{rows, Measured};
use crate::row::Section;
use crate::tornado::{self, Bar, Group};
use std::fmt::Write as _;
// A value to four significant digits or so, as the study's tables write it.
use crate::report::fmt as num;

/// The chapters of the charts: title, file, whether an id belongs.
/// Whether an id belongs to a chapter.
type Belongs = fn(&str) -> bool;

const CHAPTERS: [(&str, &str, Belongs); 4] = [
    ("Chapter 3: conventional cars", "tornado_ch3.svg", |id| {
        id.starts_with("3.")
    }),
    (
        "Chapter 5: DP of the IMA, models I–XI",
        "tornado_ch5.svg",
        |id| id.starts_with("5.") || id.starts_with("traction/"),
    ),
    ("Chapter 6: rule-based control", "tornado_ch6.svg", |id| {
        id.starts_with("6.")
    }),
    ("Appendix G: the CVT cars", "tornado_appG.svg", |id| {
        id.starts_with("G.")
    }),
];

fn pct(x: f64) -> String {
    format!("{x:+.1}")
}

fn span_text(m: &Measured, f: Factor) -> String {
    match m.span(f) {
        Some((lo, hi)) => format!("{} … {}", pct(lo), pct(hi)),
        None => "–".into(),
    }
}

/// The table: one line per thesis number, the span of each factor in % of ours.
fn table(measured: &[Measured]) -> String {
    let mut t = String::from("| id | ours | thesis | thesis vs ours |");
    for f in Factor::ALL {
        let _ = write!(t, " {} |", f.name());
    }
    t.push_str("\n|---|---|---|---|");
    for _ in Factor::ALL {
        t.push_str("---|");
    }
    t.push('\n');
    for m in measured {
        let _ = write!(
            t,
            "| `{}` | {} | {} | {} |",
            m.id,
            num(m.ours),
            num(m.thesis),
            pct(m.gap())
        );
        for f in Factor::ALL {
            let _ = write!(t, " {} |", span_text(m, f));
        }
        t.push('\n');
    }
    t
}

/// For each number more than 5 % from the thesis: how far each factor's alternatives move it
/// toward the thesis, as measured.
fn gap_notes(measured: &[Measured]) -> Vec<String> {
    let mut out = Vec::new();
    for m in measured
        .iter()
        .filter(|m| m.unit != "%" && m.gap().abs() > 5.0)
    {
        let gap = m.gap();
        let mut moves: Vec<(f64, String)> = Vec::new();
        for f in Factor::ALL {
            let Some((lo, hi)) = m.span(f) else { continue };
            let toward = if gap > 0.0 { hi } else { lo };
            let alt = m
                .values
                .iter()
                .filter(|(g, _, _)| *g == f)
                .min_by(|a, b| {
                    let d = |v: f64| ((v - m.ours) / m.ours.abs() * 100.0 - toward).abs();
                    d(a.2).total_cmp(&d(b.2))
                })
                .map_or("", |a| a.1.as_str());
            if toward * gap > 0.0 && toward.abs() >= 0.05 {
                let share = toward / gap * 100.0;
                moves.push((
                    toward,
                    format!(
                        "{} {alt} {} % ({share:.0} % of the gap)",
                        f.name(),
                        pct(toward)
                    ),
                ));
            }
        }
        moves.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
        let text = if moves.is_empty() {
            "no alternative moves it toward the thesis".to_owned()
        } else {
            moves
                .iter()
                .map(|(_, s)| s.clone())
                .collect::<Vec<_>>()
                .join(", ")
        };
        out.push(format!(
            "`{}`: the thesis is {} % from ours; the alternatives toward it: {text}.",
            m.id,
            pct(gap)
        ));
    }
    out
}

fn chart_groups(measured: &[Measured], belongs: Belongs) -> Vec<Group> {
    measured
        .iter()
        .filter(|m| belongs(&m.id) && ["l/100km", "g", "kJ"].contains(&m.unit.as_str()))
        .map(|m| Group {
            label: m.id.clone(),
            thesis: m.gap(),
            bars: Factor::ALL
                .iter()
                .filter_map(|f| {
                    m.span(*f).map(|(lo, hi)| Bar {
                        series: f.name(),
                        lo,
                        hi,
                    })
                })
                .collect(),
        })
        .collect()
}

/// The whole section.
pub fn section(
    ctx: &Ctx<'_>,
    (grid_j, levels): (f64, &Levels),
    measured: &[Measured],
    missing: &[&str],
    runs: usize,
) -> Result<Section, String> {
    let mut s = Section {
        what: format!("Every thesis number the study reproduces, rerun under each documented alternative of each unknown, one at a time ({runs} runs in parallel). DP rows run at a {grid_j} J grid{}: each value is the study's own plus the difference the alternative makes at that grid, so the coarse grid's offset cancels; rows without DP are exact. Columns: the span of each factor's alternatives in % of ours (percentage points for rows in %), – where the factor does not apply.", if ctx.fine { " (the study's, `--fine`)" } else { " (the study's grid with `--fine`)" }),
        rows: rows(measured),
        ..Section::default()
    };
    s.notes.push(format!(
        "Factors: {}.",
        Factor::ALL
            .iter()
            .map(|f| format!("`{}`: {}", f.name(), levels.meaning(*f)))
            .collect::<Vec<_>>()
            .join("; ")
    ));
    s.notes.push(format!("The table:\n\n{}", table(measured)));
    s.notes.push("Gaps over 5 %, and how far each unknown's documented alternatives move our number toward the thesis (measured above; one factor at a time, so the moves need not add):".into());
    s.notes.extend(gap_notes(measured));
    if !missing.is_empty() {
        s.notes.push(format!(
            "Not covered (no job computes them): {}.",
            missing.join(", ")
        ));
    }
    for (title, file, belongs) in CHAPTERS {
        let groups = chart_groups(measured, belongs);
        if groups.is_empty() {
            continue;
        }
        let names: Vec<&str> = Factor::ALL.iter().map(|f| f.name()).collect();
        tornado::chart(
            &ctx.figures_dir.join(file),
            &format!("{title}: what each unknown moves"),
            &names,
            &groups,
        )?;
        s.figures.push((file.into(), format!("{title}: per thesis fuel number (and traction energy), the span of each unknown's alternatives in % of our value (bars), and the thesis's own value (black mark)")));
    }
    Ok(s)
}
