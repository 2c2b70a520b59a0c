//! REPORT.md and the summary table printed at the end of the study.

use crate::row::Row;
use crate::saved::Saved;

/// A value to four significant digits or so.
pub(crate) fn fmt(x: f64) -> String {
    if x.abs() >= 100.0 {
        format!("{x:.1}")
    } else if x.abs() >= 10.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.3}")
    }
}

fn diff(r: &Row) -> String {
    match r.thesis {
        // Shares in percent compare in percentage points, not relative to each other.
        Some(t) if r.unit == "%" => format!("{:+.1} pt", r.ours - t),
        Some(t) if t != 0.0 => format!("{:+.1} %", (r.ours - t) / t * 100.0),
        _ => "".into(),
    }
}

/// Rows the tables list: the uncertainty experiment's hundreds go to summary.json only, its
/// section shows them as one table of spans.
fn listed(r: &Row) -> bool {
    !r.id.starts_with("uncertainty/")
}

/// The table printed to stdout.
pub fn summary_table(rows: &[&Row]) -> String {
    let mut s = format!(
        "{:<34} {:>10} {:>10} {:>9}  unit\n",
        "id", "ours", "thesis", "diff"
    );
    let hidden = rows.iter().filter(|r| !listed(r)).count();
    for r in rows.iter().filter(|r| listed(r)) {
        s.push_str(&format!(
            "{:<34} {:>10} {:>10} {:>9}  {}\n",
            r.id,
            fmt(r.ours),
            r.thesis.map(fmt).unwrap_or_default(),
            diff(r),
            r.unit
        ));
    }
    if hidden > 0 {
        s.push_str(&format!(
            "(and {hidden} uncertainty/… rows: summary.json, REPORT.md)\n"
        ));
    }
    s
}

/// What every report says first: the thesis, the fuel density, the models, the method.
const INTRO: &str = "Each section below runs one experiment of the thesis (\"Optimal Energy Management Strategy for the Honda Civic IMA\", TU/e) on this project's component models and compares the result with the thesis's table. Fuel in l/100 km uses a density of 0.745 kg/l (the thesis does not state its own); grams are given where the thesis gives grams. Models I–XI are the thesis's (tables 5.1–5.3): I basic (ideal battery and motor, no auxiliaries, no drag), II + battery losses, III + motor losses, IV both, V the full IMA (+ engine drag, 300 W auxiliaries, clutch losses), VI a constant battery+motor efficiency η_s, VII–XI the full IMA with idle stop (IS), brake energy recovery (BER) and charging (CH) switched on step by step. DP: deterministic dynamic programming on the battery-energy grid, the thesis's node-to-node form, SOC 0.5 at start and end.\n\n";

/// The whole report: `run` made the `n_fresh` sections it ran in `total_s`; any other
/// section was kept from an earlier output and says which command made it.
pub fn markdown(sections: &[Saved], run: &str, n_fresh: usize, total_s: f64) -> String {
    let mut md = String::from("# The Honda Civic IMA study, reproduced\n\n");
    md.push_str(INTRO);
    md.push_str(&format!(
        "Run: `{run}` — {n_fresh} experiments in {total_s:.1} s.{}\n\n",
        if sections.len() > n_fresh {
            format!(
                " The other {} sections were kept from an earlier run; each names its command.",
                sections.len() - n_fresh
            )
        } else {
            String::new()
        }
    ));
    for s in sections {
        md.push_str(&format!("## {} — {}\n\n", s.id, s.title));
        if let Some(e) = &s.error {
            md.push_str(&format!("**Failed:** {e}\n\n"));
            continue;
        }
        section_body(&mut md, s);
        let from = if s.run == run {
            String::new()
        } else {
            format!(", from an earlier run: `{}`", s.run)
        };
        md.push_str(&format!("<sub>{:.2} s{from}</sub>\n\n", s.seconds));
    }
    md
}

fn section_body(md: &mut String, s: &Saved) {
    if !s.what.is_empty() {
        md.push_str(&format!("{}\n\n", s.what));
    }
    if s.rows.iter().any(listed) {
        md.push_str(
            "| id | quantity | ours | thesis | difference | unit |\n|---|---|---|---|---|---|\n",
        );
        for r in s.rows.iter().filter(|r| listed(r)) {
            md.push_str(&format!(
                "| `{}` | {} | {} | {} | {} | {} |\n",
                r.id,
                r.quantity,
                fmt(r.ours),
                r.thesis.map(fmt).unwrap_or_else(|| "–".into()),
                diff(r),
                r.unit
            ));
        }
        md.push('\n');
    }
    for (file, caption) in &s.figures {
        md.push_str(&format!("![{caption}](figures/{file})\n\n*{caption}*\n\n"));
    }
    for n in &s.notes {
        md.push_str(&format!("- {n}\n"));
    }
    if !s.notes.is_empty() {
        md.push('\n');
    }
    if !s.csv.is_empty() {
        let names: Vec<String> = s.csv.iter().map(|f| format!("`csv/{f}`")).collect();
        md.push_str(&format!("Per-step data: {}.\n\n", names.join(", ")));
    }
}
