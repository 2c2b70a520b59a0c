//! What the study keeps of each experiment in its output's manifest: enough to rebuild the
//! report and summary when `--only` reruns some sections and keeps the others.

use crate::request::Spelling;
use crate::row::{Row, Section};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What the study keeps in its manifest (`outputs::Manifest::record`): every section of the
/// report, in report order.
pub fn record(sections: &[Saved]) -> serde_json::Value {
    serde_json::json!({ "sections": sections })
}

/// The sections an earlier study's manifest keeps. Every file name they list must be a plain
/// file name (no `/`, no `..`): a hand-edited manifest must not lead a copy outside the output.
pub fn sections(
    m: &outputs::Manifest,
    out: &Path,
    spelling: &Spelling,
) -> Result<Vec<Saved>, String> {
    let bad = |why: String| {
        format!(
            "{}: unreadable manifest ({why}); choose another {}, or pass {} to replace it whole",
            out.join(outputs::MANIFEST).display(),
            spelling.out,
            spelling.force
        )
    };
    let sections: Vec<Saved> = serde_json::from_value(m.record["sections"].clone())
        .map_err(|e| bad(format!("sections: {e}")))?;
    let plain = |n: &str| {
        let mut c = Path::new(n).components();
        matches!(
            (c.next(), c.next()),
            (Some(std::path::Component::Normal(_)), None)
        )
    };
    let sane = sections
        .iter()
        .all(|s| s.figures.iter().all(|(n, _)| plain(n)) && s.csv.iter().all(|n| plain(n)));
    if sane {
        Ok(sections)
    } else {
        Err(bad("a section names a file outside its folder".into()))
    }
}

/// One experiment's section as reported.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Saved {
    /// Experiment id (`5.5`).
    pub id: String,
    /// Title.
    pub title: String,
    /// The command that produced it.
    pub run: String,
    /// Seconds it took.
    pub seconds: f64,
    /// Why it failed, if it did.
    pub error: Option<String>,
    /// What was run.
    pub what: String,
    /// Assumptions behind gaps.
    pub notes: Vec<String>,
    /// Figures under `figures/`: (file, caption).
    pub figures: Vec<(String, String)>,
    /// CSV files under `csv/`.
    pub csv: Vec<String>,
    /// Its rows of the summary.
    pub rows: Vec<Row>,
}

impl Saved {
    /// The record of a fresh result (its CSV contents are written separately).
    pub fn new(
        id: &str,
        title: &str,
        run: &str,
        seconds: f64,
        res: &Result<Section, String>,
    ) -> Self {
        let mut s = Saved {
            id: id.into(),
            title: title.into(),
            run: run.into(),
            seconds,
            error: None,
            what: String::new(),
            notes: Vec::new(),
            figures: Vec::new(),
            csv: Vec::new(),
            rows: Vec::new(),
        };
        match res {
            Err(e) => s.error = Some(e.clone()),
            Ok(sec) => {
                s.what.clone_from(&sec.what);
                s.notes.clone_from(&sec.notes);
                s.figures.clone_from(&sec.figures);
                s.csv = sec.csv.iter().map(|(n, _)| n.clone()).collect();
                s.rows.clone_from(&sec.rows);
            }
        }
        s
    }

    /// Copies this section's files from an earlier output `from` into `to`.
    pub fn copy_files(&self, from: &Path, to: &Path) -> Result<(), String> {
        let files = self
            .figures
            .iter()
            .map(|(n, _)| format!("figures/{n}"))
            .chain(self.csv.iter().map(|n| format!("csv/{n}")));
        for f in files {
            std::fs::copy(from.join(&f), to.join(&f))
                .map_err(|e| format!("{}: cannot keep {f}: {e}", from.display()))?;
        }
        Ok(())
    }
}
