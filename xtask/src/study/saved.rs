//! What the study keeps of each experiment in its output's manifest: enough to rebuild the
//! report and summary when `--only` reruns some sections and keeps the others.

use super::outdir::MANIFEST;
use super::{Row, Section};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The manifest: who wrote the directory, and every section with the files it owns.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Always `cargo xtask study` (hybrid-ems).
    pub written_by: String,
    /// Layout version of this file.
    pub format: u32,
    /// Every file the output holds besides the manifest, relative to it: what a later
    /// run may replace.
    pub files: Vec<String>,
    /// Every section of the report, in report order.
    pub sections: Vec<Saved>,
}

/// What the manifest's `written_by` says.
pub const WRITTEN_BY: &str = "cargo xtask study (hybrid-ems)";

impl Manifest {
    /// A manifest of `sections` and `files`.
    pub fn new(sections: Vec<Saved>, files: Vec<String>) -> Self {
        Self {
            written_by: WRITTEN_BY.into(),
            format: 1,
            files,
            sections,
        }
    }

    /// Whether every name it lists is a plain file name (no `/`, no `..`): a hand-edited
    /// manifest must not lead a copy outside the output.
    pub fn is_sane(&self) -> bool {
        let plain = |n: &str| {
            let mut c = Path::new(n).components();
            matches!(
                (c.next(), c.next()),
                (Some(std::path::Component::Normal(_)), None)
            )
        };
        self.written_by == WRITTEN_BY
            && self
                .sections
                .iter()
                .all(|s| s.figures.iter().all(|(n, _)| plain(n)) && s.csv.iter().all(|n| plain(n)))
    }

    /// Writes the manifest into `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), String> {
        let text = serde_json::to_string_pretty(self).map_err(|e| e.to_string())?;
        std::fs::write(dir.join(MANIFEST), text).map_err(|e| format!("{MANIFEST}: {e}"))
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
