//! What fixes moved on purpose (`studies/moves.json`): each moved id's value before the fix
//! beside this run's, so the report says how much each moved.

use crate::report::fmt;
use crate::saved::Saved;
use serde::Deserialize;
use std::collections::BTreeMap;

/// `studies/moves.json`, embedded so the study runs from any directory.
const FILE: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../studies/moves.json"
));

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Moves {
    #[allow(dead_code)]
    about: String,
    fixes: Vec<Fix>,
}

/// One fix and the values it moved.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Fix {
    fix: String,
    issue: u32,
    commit: String,
    before: BTreeMap<String, f64>,
}

/// The report's last section: per fix, each moved id this run measured, before and now and
/// the relative change; empty where the run measured none of them.
pub fn section(sections: &[Saved]) -> Result<String, String> {
    let moves: Moves =
        serde_json::from_str(FILE).map_err(|e| format!("studies/moves.json: {e}"))?;
    let now: BTreeMap<&str, f64> = sections
        .iter()
        .flat_map(|s| &s.rows)
        .map(|r| (r.id.as_str(), r.ours))
        .collect();
    let mut md = String::new();
    for f in &moves.fixes {
        let lines: Vec<String> = f
            .before
            .iter()
            .filter_map(|(id, old)| {
                let new = now.get(id.as_str())?;
                let change = if *old == 0.0 {
                    "–".to_string()
                } else {
                    format!("{:+.2} %", (new - old) / old.abs() * 100.0)
                };
                Some(format!(
                    "| `{id}` | {} | {} | {change} |\n",
                    fmt(*old),
                    fmt(*new)
                ))
            })
            .collect();
        if lines.is_empty() {
            continue;
        }
        md.push_str(&format!(
            "Issue {}, commit {}: {}.\n\n| id | before | now | change |\n|---|---|---|---|\n{}\n",
            f.issue,
            f.commit,
            f.fix,
            lines.concat()
        ));
    }
    Ok(if md.is_empty() {
        md
    } else {
        format!("## What fixes moved\n\nValues a fix moved on purpose (`studies/moves.json`), before it and in this run.\n\n{md}")
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::row::Row;

    #[test]
    fn each_moved_id_the_run_measured_gets_its_change() {
        let moves: Moves = serde_json::from_str(FILE).unwrap();
        let (id, old) = moves.fixes[0].before.iter().next().unwrap();
        let s = Saved {
            id: "x".into(),
            title: String::new(),
            run: String::new(),
            seconds: 0.0,
            error: None,
            what: String::new(),
            notes: Vec::new(),
            figures: Vec::new(),
            csv: Vec::new(),
            rows: vec![Row {
                id: id.clone(),
                quantity: "fuel".into(),
                unit: "l/100km".into(),
                ours: old * 1.01,
                thesis: None,
            }],
        };
        let md = section(&[s]).unwrap();
        assert!(
            md.contains(&format!(
                "| `{id}` | {} | {} | +1.00 % |",
                fmt(*old),
                fmt(old * 1.01)
            )),
            "{md}"
        );
        assert_eq!(
            md.matches("| `").count(),
            1,
            "only the ids the run measured: {md}"
        );
        assert!(section(&[]).unwrap().is_empty());
    }
}
