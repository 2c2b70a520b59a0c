//! A sweep's output directory: a marker saying which sweep and shard it holds, one file per
//! finished design (what a killed run resumes from), and the tables built from them.
//!
//! ```text
//! OUT/.hybrid-ems-sweep.json   marker: fingerprint, shard, design count, axes, who wrote it
//! OUT/designs/0000017.json     the rows of design 17, written atomically when it finishes
//! OUT/results.csv, results.jsonl, settings.json   written at the end, from designs/
//! ```

use crate::error::SweepError;
use crate::run::DesignResult;
use crate::setup::Sweep;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The marker file in every output directory a sweep writes.
pub const MARKER: &str = outputs::SWEEP_MARKER;

/// The commands that write a sweep's folder: a shard run, a merge, and the job directory of
/// `--slurm` (which its merge job later writes into).
pub const COMMANDS: [&str; 3] = ["sweep", "sweep merge", "sweep --slurm"];

/// Writes files atomically (all or nothing).
pub trait Writer: Sync {
    /// Writes every `(path, bytes)`, each replaced whole.
    fn write(&self, files: &[(&Path, &[u8])]) -> Result<(), String>;
}

/// `outputs::write_files`: a temporary beside each target, registered and journaled (a
/// front end's signal handler removes it; after a kill the next run does), then renamed.
#[derive(Debug, Clone, Copy, Default)]
pub struct PlainWriter;

impl Writer for PlainWriter {
    fn write(&self, files: &[(&Path, &[u8])]) -> Result<(), String> {
        outputs::write_files(files).map_err(|e| e.to_string())
    }
}

/// Which slice of the designs a run takes: design `i` belongs to shard `i mod n + 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, 1 to `n`.
    pub k: usize,
    /// Shards in all.
    pub n: usize,
}

impl Shard {
    /// Every design.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// Parses `K/N` (1 ≤ K ≤ N ≤ 100000).
    pub fn parse(s: &str) -> Result<Self, String> {
        let bad = || format!("--shard {s}: expected K/N with 1 <= K <= N <= 100000 (e.g. 2/8)");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || k > n || n > 100_000 {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// Whether design `id` is this shard's.
    pub fn has(&self, id: usize) -> bool {
        id % self.n == self.k - 1
    }

    /// This shard's designs of `n_designs`.
    pub fn ids(&self, n_designs: usize) -> Vec<usize> {
        (self.k - 1..n_designs).step_by(self.n).collect()
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// What the marker records.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Marker {
    /// The sweep's name.
    pub sweep: String,
    /// Its fingerprint.
    pub fingerprint: String,
    /// `K/N`, or `merged`.
    pub shard: String,
    /// Designs in the whole sweep.
    pub n_designs: usize,
    /// Axis names, in order (the CSV's columns).
    pub axes: Vec<String>,
    /// The command that made the folder (none in markers of earlier versions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub written_by: Option<outputs::Owner>,
}

impl Marker {
    /// Whether `other` marks the same run: sweep, shard, designs and axes (whichever sweep
    /// command wrote it).
    pub fn same_run(&self, other: &Marker) -> bool {
        (
            &self.sweep,
            &self.fingerprint,
            &self.shard,
            self.n_designs,
            &self.axes,
        ) == (
            &other.sweep,
            &other.fingerprint,
            &other.shard,
            other.n_designs,
            &other.axes,
        )
    }

    /// The command this marker is written by.
    fn command(&self) -> &str {
        self.written_by
            .as_ref()
            .map_or("sweep", |o| o.command.as_str())
    }
}

fn store_err(path: &Path, detail: impl Into<String>) -> SweepError {
    SweepError::Store {
        path: path.to_path_buf(),
        detail: detail.into(),
    }
}

/// Reads the marker of `dir`, if it has one.
pub fn read_marker(dir: &Path) -> Result<Option<Marker>, SweepError> {
    let path = dir.join(MARKER);
    match std::fs::read_to_string(&path) {
        Ok(t) => serde_json::from_str(&t)
            .map(Some)
            .map_err(|e| store_err(&path, format!("unreadable marker: {e}"))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(store_err(&path, e.to_string())),
    }
}

/// Prepares `dir` for `marker`: a new or empty directory gets the marker; one with the
/// same run's marker is resumed; anything else is refused, naming the file in the way and the
/// command that wrote the folder (nothing is ever deleted).
pub fn open(dir: &Path, marker: &Marker, w: &dyn Writer) -> Result<(), SweepError> {
    let cmd = outputs::Command {
        name: marker.command(),
        option: "--out",
        force: None,
    };
    let ours =
        outputs::check_add(dir, &cmd, &COMMANDS).map_err(|e| SweepError::Output(e.to_string()))?;
    if !ours {
        std::fs::create_dir_all(dir).map_err(|e| store_err(dir, e.to_string()))?;
        let bytes = serde_json::to_vec_pretty(marker).map_err(|e| store_err(dir, e.to_string()))?;
        w.write(&[(&dir.join(MARKER), &bytes)])
            .map_err(|e| store_err(dir, e))?;
    } else {
        let m = read_marker(dir)?.ok_or_else(|| store_err(dir, "no sweep marker"))?;
        if m.fingerprint != marker.fingerprint {
            return Err(store_err(dir, format!(
                "holds results of another sweep (`{}`, or this one before an edit of the sweep, vehicle, cycle or controller files, or another program version); choose a new --out",
                m.sweep
            )));
        }
        if !m.same_run(marker) {
            return Err(store_err(dir, format!(
                "holds shard {} of this sweep (written by `{}`), not {}; give each shard its own --out",
                m.shard, m.command(), marker.shard
            )));
        }
    }
    let designs = dir.join("designs");
    std::fs::create_dir_all(&designs).map_err(|e| store_err(&designs, e.to_string()))
}

/// The file of design `id` in `dir`.
pub fn design_path(dir: &Path, id: usize) -> PathBuf {
    dir.join("designs").join(format!("{id:07}.json"))
}

/// Writes one finished design, atomically.
pub fn write_design(dir: &Path, r: &DesignResult, w: &dyn Writer) -> Result<(), SweepError> {
    let path = design_path(dir, r.design);
    let bytes = serde_json::to_vec(r).map_err(|e| store_err(&path, e.to_string()))?;
    w.write(&[(&path, &bytes)]).map_err(|e| store_err(&path, e))
}

/// The finished designs in `dir` of sweep `fingerprint`, by number. A file that does not
/// parse, or belongs to another sweep, is reported in `unusable` (and its design rerun).
pub fn finished(
    dir: &Path,
    fingerprint: &str,
) -> Result<(BTreeMap<usize, DesignResult>, Vec<PathBuf>), SweepError> {
    let designs = dir.join("designs");
    let mut done = BTreeMap::new();
    let mut unusable = Vec::new();
    let entries = match std::fs::read_dir(&designs) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((done, unusable)),
        Err(e) => return Err(store_err(&designs, e.to_string())),
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(id) = name
            .strip_suffix(".json")
            .filter(|s| s.len() == 7 && s.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|s| s.parse::<usize>().ok())
        else {
            continue;
        };
        let parsed = std::fs::read(e.path())
            .ok()
            .and_then(|b| serde_json::from_slice::<DesignResult>(&b).ok())
            .filter(|r| r.design == id && r.fingerprint == fingerprint);
        match parsed {
            Some(r) => {
                done.insert(id, r);
            }
            None => unusable.push(e.path()),
        }
    }
    Ok((done, unusable))
}

/// The marker a run of `sweep` in `shard` writes (`merged`: written by `sweep merge`).
pub fn marker_for(sweep: &Sweep, shard: &str) -> Marker {
    let command = if shard == "merged" {
        "sweep merge"
    } else {
        "sweep"
    };
    Marker {
        written_by: Some(outputs::Owner::new(command)),
        sweep: sweep.file.name.clone(),
        fingerprint: sweep.fingerprint.clone(),
        shard: shard.to_string(),
        n_designs: sweep.n_designs(),
        axes: sweep.file.axes.iter().map(|a| a.name.clone()).collect(),
    }
}
