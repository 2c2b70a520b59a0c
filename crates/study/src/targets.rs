//! The targets of `studies/targets.json` against what a section measured: a table for the
//! section's notes, so a target a method misses is read in the report, not hidden in a
//! looser test.

use serde::Deserialize;

/// `studies/targets.json`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Targets {
    /// What the file is.
    #[allow(dead_code)]
    about: String,
    targets: Vec<Target>,
}

/// One target over a list of ids.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Target {
    /// The study section that reports it.
    section: String,
    /// The target in words.
    what: String,
    /// Where the target comes from.
    from: String,
    /// Lowest value that meets it (none: no lower bound).
    min: Option<f64>,
    /// Highest value that meets it.
    max: f64,
    /// Unit of the values.
    unit: String,
    /// The values it is held to.
    ids: Vec<String>,
}

/// `studies/targets.json`, embedded so the study runs from any directory.
const FILE: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../studies/targets.json"
));

/// The targets of `section` against `measured` (id, value) as a markdown note, or `None`
/// when the section has none; ids the run did not measure (`--quick`) are listed as such.
pub fn note(section: &str, measured: &[(String, f64)]) -> Result<Option<String>, String> {
    let all: Targets =
        serde_json::from_str(FILE).map_err(|e| format!("studies/targets.json: {e}"))?;
    let mine: Vec<&Target> = all
        .targets
        .iter()
        .filter(|t| t.section == section)
        .collect();
    if mine.is_empty() {
        return Ok(None);
    }
    let mut md = String::from(
        "Targets (`studies/targets.json`), each against this section's own runs on its own grid (above); a target missed is reported here, never loosened in a test.\n",
    );
    for t in mine {
        let bound = match t.min {
            Some(lo) => format!("[{lo}, {}] {}", t.max, t.unit),
            None => format!("≤ {} {}", t.max, t.unit),
        };
        md.push_str(&format!(
            "\n**{}** — {bound}; from {}.\n\n| id | measured | |\n|---|---|---|\n",
            t.what, t.from
        ));
        for id in &t.ids {
            let value = measured.iter().find(|(i, _)| i == id).map(|(_, v)| *v);
            let (shown, verdict) = match value {
                None => ("not run".to_string(), "–".to_string()),
                Some(v) => (format!("{v:+.4}"), verdict(v, t.min, t.max)),
            };
            md.push_str(&format!("| `{id}` | {shown} | {verdict} |\n"));
        }
    }
    Ok(Some(md))
}

/// `met`, or by how much `v` lies outside [min, max].
fn verdict(v: f64, min: Option<f64>, max: f64) -> String {
    let outside = (v - max).max(min.map_or(0.0, |lo| lo - v));
    if outside > 0.0 {
        format!("**missed** by {outside:.4}")
    } else {
        "met".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_target_of_the_file_names_a_section_of_the_study_and_reads() {
        let all: Targets = serde_json::from_str(FILE).unwrap();
        for t in &all.targets {
            assert!(
                crate::experiments::entries()
                    .iter()
                    .any(|e| e.id == t.section),
                "{}: no section {}",
                t.what,
                t.section
            );
            assert!(t.min.is_none_or(|lo| lo < t.max) && !t.ids.is_empty());
        }
    }

    #[test]
    fn a_value_outside_its_bound_is_a_miss_by_how_much() {
        let ids = [
            (
                "strategies/civic_ima_mt/nedc/a_ecms/delta_soc".to_string(),
                0.046,
            ),
            (
                "strategies/civic_ima_mt/ftp75/a_ecms/delta_soc".to_string(),
                -0.01,
            ),
        ];
        let md = note("strategies", &ids).unwrap().unwrap();
        assert!(md.contains("[-0.02, 0.02] SOC; from"), "{md}");
        for line in [
            "| `strategies/civic_ima_mt/nedc/a_ecms/delta_soc` | +0.0460 | **missed** by 0.0260 |",
            "| `strategies/civic_ima_mt/ftp75/a_ecms/delta_soc` | -0.0100 | met |",
            "| `strategies/civic_ima_mt/us06/a_ecms/delta_soc` | not run | – |",
        ] {
            assert!(md.contains(line), "{line} not in\n{md}");
        }
        assert_eq!(verdict(-3.0, None, 2.0), "met");
        assert_eq!(verdict(-0.03, Some(-0.02), 0.02), "**missed** by 0.0100");
        assert!(note("3.1", &ids).unwrap().is_none());
    }
}
