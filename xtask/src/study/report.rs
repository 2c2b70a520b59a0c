//! REPORT.md and the summary table printed at the end of the study.

use super::{Row, Section, StudyArgs};

fn fmt(x: f64) -> String {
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

/// The table printed to stdout.
pub fn summary_table(rows: &[&Row]) -> String {
    let mut s = format!(
        "{:<34} {:>10} {:>10} {:>9}  unit\n",
        "id", "ours", "thesis", "diff"
    );
    for r in rows {
        s.push_str(&format!(
            "{:<34} {:>10} {:>10} {:>9}  {}\n",
            r.id,
            fmt(r.ours),
            r.thesis.map(fmt).unwrap_or_default(),
            diff(r),
            r.unit
        ));
    }
    s
}

/// The whole report.
pub fn markdown(
    results: &[(String, String, Result<Section, String>, f64)],
    total_s: f64,
    a: &StudyArgs,
) -> String {
    let mut md = String::from("# The Honda Civic IMA study, reproduced\n\n");
    md.push_str("Each section below runs one experiment of the thesis (\"Optimal Energy Management Strategy for the Honda Civic IMA\", TU/e) on this project's component models and compares the result with the thesis's table. Fuel in l/100 km uses a density of 0.745 kg/l (the thesis does not state its own); grams are given where the thesis gives grams. Models I–XI are the thesis's (tables 5.1–5.3): I basic (ideal battery and motor, no auxiliaries, no drag), II + battery losses, III + motor losses, IV both, V the full IMA (+ engine drag, 300 W auxiliaries, clutch losses), VI a constant battery+motor efficiency η_s, VII–XI the full IMA with idle stop (IS), brake energy recovery (BER) and charging (CH) switched on step by step. DP: deterministic dynamic programming on the battery-energy grid, the thesis's node-to-node form, SOC 0.5 at start and end.\n\n");
    md.push_str(&format!(
        "Run: `cargo xtask study{}{}{}` — {} experiments in {:.1} s.\n\n",
        if a.quick { " --quick" } else { "" },
        if a.fine { " --fine" } else { "" },
        a.only
            .as_ref()
            .map(|o| format!(" --only {o}"))
            .unwrap_or_default(),
        results.len(),
        total_s
    ));
    for (id, title, res, secs) in results {
        md.push_str(&format!("## {id} — {title}\n\n"));
        match res {
            Err(e) => md.push_str(&format!("**Failed:** {e}\n\n")),
            Ok(sec) => {
                if !sec.what.is_empty() {
                    md.push_str(&format!("{}\n\n", sec.what));
                }
                if !sec.rows.is_empty() {
                    md.push_str("| id | quantity | ours | thesis | difference | unit |\n|---|---|---|---|---|---|\n");
                    for r in &sec.rows {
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
                for (file, caption) in &sec.figures {
                    md.push_str(&format!("![{caption}](figures/{file})\n\n*{caption}*\n\n"));
                }
                for n in &sec.notes {
                    md.push_str(&format!("- {n}\n"));
                }
                if !sec.notes.is_empty() {
                    md.push('\n');
                }
                if !sec.csv.is_empty() {
                    let names: Vec<String> =
                        sec.csv.iter().map(|(f, _)| format!("`csv/{f}`")).collect();
                    md.push_str(&format!("Per-step data: {}.\n\n", names.join(", ")));
                }
                md.push_str(&format!("<sub>{secs:.2} s</sub>\n\n"));
            }
        }
    }
    md
}
