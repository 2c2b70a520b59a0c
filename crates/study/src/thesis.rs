//! The study's data, one file per experiment: `studies/thesis/<id>.json` holds what the
//! experiment runs (`runs`: presets, cycles, models, grids; each experiment reads its own
//! shape) and the published numbers its rows are compared with (`thesis`), each with where
//! the thesis (or its Appendix F paper) gives it. The files are embedded in the library, so
//! the study runs from any directory.
//!
//! A published number names the summary ids it is compared with: the study fills the
//! `thesis` column of those rows after the experiment ran, so adding a number to compare
//! with is an edit of the file alone. An id that names no row of a full run (not `--quick`,
//! which leaves rows out) fails the experiment: a value in the file is never unused.

use crate::row::Row;
use serde::Deserialize;
use std::collections::BTreeSet;

/// One experiment's file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    /// The experiment (the file's name without `.json`).
    experiment: String,
    /// What the file holds, in words.
    about: String,
    /// What the experiment runs, in its own shape.
    runs: serde_json::Value,
    /// The published numbers the experiment's rows are compared with.
    #[serde(default)]
    thesis: Vec<Published>,
}

/// One published number.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Published {
    /// The summary ids compared with it.
    ids: Vec<String>,
    /// The number, in the unit of its rows.
    #[serde(default)]
    value: Option<f64>,
    /// Instead of `value`: `(a / b − 1) · 100` of two numbers of the same file, named by
    /// one of their ids each (a difference the thesis states as two numbers).
    #[serde(default)]
    percent_above: Option<[String; 2]>,
    /// The table, figure or text it is read from.
    source: String,
    /// The page(s) of the thesis (`../shared/seed/thesis-civic-ima-ems.txt`).
    page: String,
    /// The thesis's own words or table cell, where they say more than the number.
    #[serde(default)]
    #[allow(dead_code)] // documentation for the reader of the file
    quote: Option<String>,
}

/// An experiment's data, read and checked.
#[derive(Debug)]
pub struct Data {
    /// The file's name, for messages (`studies/thesis/5.5.json`).
    pub file: String,
    /// What the experiment runs.
    pub runs: serde_json::Value,
    /// (id, number) of every id the file compares.
    values: Vec<(String, f64)>,
}

impl Data {
    /// Reads the file of experiment `id` from its `text`, checking that it names `id`, that
    /// every number is given once (a finite `value` or a `percent_above` of two plain values
    /// of the file) and that no id is compared twice.
    pub fn parse(id: &str, text: &str) -> Result<Self, String> {
        let file = format!("studies/thesis/{id}.json");
        let bad = |why: String| format!("{file}: {why}");
        let f: File = serde_json::from_str(text).map_err(|e| bad(e.to_string()))?;
        if f.experiment != id {
            return Err(bad(format!(
                "experiment: `{}`, expected `{id}`",
                f.experiment
            )));
        }
        if f.about.trim().is_empty() {
            return Err(bad("about: empty".into()));
        }
        let plain = |name: &str| {
            f.thesis
                .iter()
                .find(|p| p.ids.iter().any(|i| i == name))
                .and_then(|p| p.value.filter(|_| p.percent_above.is_none()))
                .ok_or_else(|| {
                    bad(format!(
                        "percent_above: `{name}` is no plain value of the file"
                    ))
                })
        };
        let mut values = Vec::new();
        let mut seen = BTreeSet::new();
        for p in &f.thesis {
            let what = p.ids.first().cloned().unwrap_or_default();
            if p.ids.is_empty() || p.source.trim().is_empty() || p.page.trim().is_empty() {
                return Err(bad(format!(
                    "`{what}`: every number needs ids, a source and a page"
                )));
            }
            let v = match (p.value, &p.percent_above) {
                (Some(v), None) if v.is_finite() => v,
                (None, Some([a, b])) => (plain(a)? / plain(b)? - 1.0) * 100.0,
                _ => {
                    return Err(bad(format!(
                        "`{what}`: give a finite `value` or `percent_above`, not both"
                    )))
                }
            };
            for id in &p.ids {
                if !seen.insert(id.clone()) {
                    return Err(bad(format!("`{id}` is compared twice")));
                }
                values.push((id.clone(), v));
            }
        }
        Ok(Data {
            file,
            runs: f.runs,
            values,
        })
    }

    /// What the experiment runs, as its own type (an unknown or missing field is an error
    /// naming the file).
    pub fn plan<T: serde::de::DeserializeOwned>(&self) -> Result<T, String> {
        serde_json::from_value(self.runs.clone()).map_err(|e| format!("{}: runs: {e}", self.file))
    }

    /// The published number compared with `id` (for a figure that shows it).
    pub fn value(&self, id: &str) -> Result<f64, String> {
        self.values
            .iter()
            .find(|(i, _)| i == id)
            .map(|(_, v)| *v)
            .ok_or_else(|| format!("{}: no published number for `{id}`", self.file))
    }

    /// Whether the file compares `id` with a published number.
    pub fn compares(&self, id: &str) -> bool {
        self.values.iter().any(|(i, _)| i == id)
    }

    /// Fills the `thesis` column of `rows` from the file; with `complete` (a full run, which
    /// makes every row) an id of the file that names no row is an error.
    pub fn fill(&self, rows: &mut [Row], complete: bool) -> Result<(), String> {
        let mut unused: Vec<&str> = Vec::new();
        for (id, v) in &self.values {
            match rows.iter_mut().find(|r| r.id == *id) {
                Some(r) if r.thesis.is_some() => {
                    return Err(format!(
                        "{}: `{id}` already has a published number from elsewhere",
                        self.file
                    ))
                }
                Some(r) => r.thesis = Some(*v),
                None => unused.push(id),
            }
        }
        if complete && !unused.is_empty() {
            return Err(format!(
                "{}: compares ids that no row of the experiment has: {}",
                self.file,
                unused.join(", ")
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(thesis: &str) -> String {
        format!(
            r#"{{"experiment": "x", "about": "a test", "runs": {{"n": 1}}, "thesis": [{thesis}]}}"#
        )
    }

    const A: &str = r#"{"ids": ["x/a", "x/a2"], "value": 4.61, "source": "table 1", "page": "3"}"#;
    const B: &str = r#"{"ids": ["x/b"], "value": 4.57, "source": "table 1", "page": "3"}"#;

    fn row(id: &str) -> Row {
        Row::other(id, "fuel", "l/100km", 1.0)
    }

    #[test]
    fn a_number_fills_every_row_it_names_and_a_derived_one_is_computed() {
        let d = Data::parse(
            "x",
            &file(&format!(
                r#"{A}, {B}, {{"ids": ["x/c"], "percent_above": ["x/a2", "x/b"], "source": "t", "page": "4"}}"#
            )),
        )
        .unwrap();
        let mut rows = vec![row("x/a"), row("x/a2"), row("x/b"), row("x/c"), row("x/d")];
        d.fill(&mut rows, true).unwrap();
        let got: Vec<Option<f64>> = rows.iter().map(|r| r.thesis).collect();
        assert_eq!(
            got,
            [
                Some(4.61),
                Some(4.61),
                Some(4.57),
                Some((4.61 / 4.57 - 1.0) * 100.0),
                None
            ]
        );
        assert_eq!(d.value("x/b"), Ok(4.57));
        assert!(d
            .value("x/d")
            .unwrap_err()
            .contains("no published number for `x/d`"));
        assert_eq!(d.plan::<serde_json::Value>().unwrap()["n"], 1);
    }

    #[test]
    fn an_id_no_row_has_fails_a_full_run_only() {
        let d = Data::parse("x", &file(&format!("{A}, {B}"))).unwrap();
        let mut rows = vec![row("x/a"), row("x/b")];
        let e = d.fill(&mut rows, true).unwrap_err();
        assert!(
            e.contains("studies/thesis/x.json") && e.contains("x/a2"),
            "{e}"
        );
        d.fill(&mut [row("x/a")], false).unwrap();
        let mut twice = vec![Row::other("x/a", "fuel", "l/100km", 1.0).compared(Some(2.0))];
        assert!(d
            .fill(&mut twice, false)
            .unwrap_err()
            .contains("already has"));
    }

    #[test]
    fn a_malformed_file_is_refused_naming_the_file_and_the_number() {
        let refused = |text: &str, why: &str| {
            let e = Data::parse("x", text).unwrap_err();
            assert!(
                e.starts_with("studies/thesis/x.json: ") && e.contains(why),
                "{e}"
            );
        };
        refused(&file(A).replace("\"x\"", "\"y\""), "expected `x`");
        refused(&file(&format!("{A}, {A}")), "compared twice");
        refused(
            &file(&A.replace(
                r#""value": 4.61"#,
                r#""value": 4.61, "percent_above": ["x/b", "x/b"]"#,
            )),
            "not both",
        );
        refused(
            &file(&A.replace(r#""page": "3""#, r#""page": """#)),
            "a source and a page",
        );
        refused(
            &file(
                r#"{"ids": ["x/c"], "percent_above": ["x/a", "x/b"], "source": "t", "page": "4"}"#,
            ),
            "no plain value",
        );
        refused(&file(&A.replace("source", "sourc")), "unknown field");
        refused(&file(A).replace("\"runs\"", "\"run\""), "unknown field");
        let d = Data::parse("x", &file(A)).unwrap();
        let e = d.plan::<Vec<String>>().unwrap_err();
        assert!(e.starts_with("studies/thesis/x.json: runs: "), "{e}");
    }
}
