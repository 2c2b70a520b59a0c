//! Who wrote an output folder: the manifest every folder command leaves in it (the command
//! and program version, the files it wrote), and the records of earlier versions, recognised
//! by what they hold.

use crate::error::OutputError;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::Path;

/// The manifest of a folder a command writes whole (the study, `accelerate`).
pub const MANIFEST: &str = ".hybrid-ems.json";

/// The manifest the study and `accelerate` wrote before manifests named their command
/// (`written_by: "cargo xtask study (hybrid-ems)"`, `format: 1`); read, never written.
pub const LEGACY_MANIFEST: &str = ".hybrid-ems-study.json";

/// The marker of a sweep's folder (its fingerprint, shard and axes; `crates/sweep`), which
/// since manifests name their command also says which sweep command wrote it.
pub const SWEEP_MARKER: &str = ".hybrid-ems-sweep.json";

/// Every file name this program's records take in a folder.
pub const RECORDS: [&str; 3] = [MANIFEST, LEGACY_MANIFEST, SWEEP_MARKER];

const PROGRAM: &str = "hybrid-ems";
const UNKNOWN_VERSION: &str = "unknown";
const LEGACY_WRITTEN_BY: &str = "cargo xtask study (hybrid-ems)";

/// What `accelerate --out` writes besides its manifest: how an old manifest with no sections
/// is told from a study's.
const ACCELERATE_FILES: [&str; 3] = [
    "accelerate.json",
    "csv/accelerate.csv",
    "figures/accelerate_power.svg",
];

/// The command and program version that wrote a folder.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Owner {
    /// The command as typed after the program (`study`, `accelerate`, `sweep`, `sweep merge`,
    /// `sweep --slurm`); the Python package's functions write under the CLI's names.
    pub command: String,
    /// Always `hybrid-ems`.
    pub program: String,
    /// The program version, or `unknown` for a folder of an earlier version.
    pub version: String,
}

impl Owner {
    /// `command` of this program version.
    pub fn new(command: &str) -> Self {
        Self {
            command: command.to_string(),
            program: PROGRAM.to_string(),
            version: env!("CARGO_PKG_VERSION").to_string(),
        }
    }

    fn earlier(command: &str, version: Option<&str>) -> Self {
        Self {
            command: command.to_string(),
            program: PROGRAM.to_string(),
            version: version.unwrap_or(UNKNOWN_VERSION).to_string(),
        }
    }
}

impl std::fmt::Display for Owner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.version == UNKNOWN_VERSION {
            write!(f, "`{}` (an earlier {})", self.command, self.program)
        } else {
            write!(f, "`{}` ({} {})", self.command, self.program, self.version)
        }
    }
}

/// The manifest of a folder written whole: who wrote it and every file in it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The command that wrote the folder.
    pub written_by: Owner,
    /// Layout version of this file: 2 (1 was [`LEGACY_MANIFEST`]).
    pub format: u32,
    /// Every file the folder holds besides the manifest, relative to it: what a later run of
    /// the same command may replace.
    pub files: Vec<String>,
    /// What the command keeps for its own later runs (the study: its sections); null if none.
    #[serde(default, skip_serializing_if = "Value::is_null")]
    pub record: Value,
}

impl Manifest {
    /// The current layout version.
    pub const FORMAT: u32 = 2;

    /// The manifest `command` writes, listing `files`, with its own `record`.
    pub fn new(command: &str, files: Vec<String>, record: Value) -> Self {
        Self {
            written_by: Owner::new(command),
            format: Self::FORMAT,
            files,
            record,
        }
    }

    /// Writes it into `dir` (a folder being built, not yet in place).
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        let path = dir.join(MANIFEST);
        let text = serde_json::to_string_pretty(self).map_err(|e| {
            OutputError::io(&path, "cannot write", std::io::Error::other(e.to_string()))
        })?;
        std::fs::write(&path, text).map_err(|e| OutputError::io(&path, "cannot write", e))
    }
}

/// What an existing folder's records say of it.
#[derive(Debug, Clone, PartialEq)]
pub enum Record {
    /// No record of ours.
    None,
    /// A manifest (current or earlier layout) naming its writer and files.
    Manifest(Manifest),
    /// A sweep's marker: the sweep command that wrote the folder.
    Sweep(Owner),
}

impl Record {
    /// Who wrote the folder, if this program did.
    pub fn owner(&self) -> Option<&Owner> {
        match self {
            Record::None => None,
            Record::Manifest(m) => Some(&m.written_by),
            Record::Sweep(o) => Some(o),
        }
    }
}

/// A record file that exists but does not read as one.
#[derive(Debug, Clone, PartialEq)]
pub struct Unreadable {
    /// The file.
    pub file: &'static str,
    /// Why.
    pub detail: String,
}

/// Reads the records of `dir`: its manifest, else a sweep's marker, else an earlier version's
/// manifest (told apart by what it lists). `Err` names a record file that does not parse.
pub fn identify(dir: &Path) -> Result<Record, Unreadable> {
    if let Some(text) = read(dir, MANIFEST) {
        return serde_json::from_str::<Manifest>(&text)
            .map(Record::Manifest)
            .map_err(|e| Unreadable {
                file: MANIFEST,
                detail: e.to_string(),
            });
    }
    if let Some(text) = read(dir, SWEEP_MARKER) {
        return sweep_owner(dir, &text)
            .map(Record::Sweep)
            .ok_or_else(|| Unreadable {
                file: SWEEP_MARKER,
                detail: "not a sweep marker".into(),
            });
    }
    if let Some(text) = read(dir, LEGACY_MANIFEST) {
        return legacy(&text)
            .map(Record::Manifest)
            .ok_or_else(|| Unreadable {
                file: LEGACY_MANIFEST,
                detail: "not a manifest of this program".into(),
            });
    }
    Ok(Record::None)
}

fn read(dir: &Path, name: &str) -> Option<String> {
    let path = dir.join(name);
    std::fs::symlink_metadata(&path).ok()?;
    // A record that exists but cannot be read is unreadable, not absent.
    Some(std::fs::read_to_string(path).unwrap_or_default())
}

/// The writer a sweep marker names; a marker from before that is told by its shard: `merged`
/// is a merge's output, or with `slurm/` beside it the job directory of `sweep --slurm`. The
/// version then comes from the folder's `settings.json`, where a finished run wrote one.
fn sweep_owner(dir: &Path, text: &str) -> Option<Owner> {
    let v: Value = serde_json::from_str(text).ok()?;
    v.get("fingerprint")?.as_str()?;
    if let Some(w) = v.get("written_by") {
        return serde_json::from_value(w.clone()).ok();
    }
    let command = match v.get("shard")?.as_str()? {
        "merged" if dir.join("slurm").is_dir() => "sweep --slurm",
        "merged" => "sweep merge",
        _ => "sweep",
    };
    let settings: Option<Value> = std::fs::read_to_string(dir.join("settings.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    let version = settings
        .as_ref()
        .and_then(|s| s.get("program")?.get("version")?.as_str());
    Some(Owner::earlier(command, version))
}

/// An earlier version's manifest: the study's, or `accelerate`'s (no sections, only its
/// three files), which both wrote as the study's.
fn legacy(text: &str) -> Option<Manifest> {
    let v: Value = serde_json::from_str(text).ok()?;
    if v.get("written_by")?.as_str()? != LEGACY_WRITTEN_BY {
        return None;
    }
    let files: Vec<String> = serde_json::from_value(v.get("files")?.clone()).ok()?;
    let sections = v.get("sections")?.as_array()?;
    let accelerate = sections.is_empty()
        && !files.is_empty()
        && files.iter().all(|f| ACCELERATE_FILES.contains(&f.as_str()));
    let (command, record) = if accelerate {
        ("accelerate", Value::Null)
    } else {
        ("study", serde_json::json!({ "sections": sections }))
    };
    Some(Manifest {
        written_by: Owner::earlier(command, None),
        format: v.get("format")?.as_u64()?.try_into().ok()?,
        files,
        record,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_old_manifest_is_the_study_s_or_accelerate_s_by_what_it_lists() {
        let old = |files: &str, sections: &str| {
            format!(
                r#"{{"written_by": "{LEGACY_WRITTEN_BY}", "format": 1, "files": {files}, "sections": {sections}}}"#
            )
        };
        let acc = legacy(&old(
            r#"["accelerate.json", "csv/accelerate.csv", "figures/accelerate_power.svg"]"#,
            "[]",
        ))
        .unwrap();
        assert_eq!(acc.written_by.command, "accelerate");
        let study = legacy(&old(r#"["REPORT.md", "csv/accelerate.csv"]"#, "[]")).unwrap();
        assert_eq!(study.written_by.command, "study");
        let study = legacy(&old(r#"["accelerate.json"]"#, r#"[{"id": "3.1"}]"#)).unwrap();
        assert_eq!(study.written_by.command, "study");
        assert_eq!(study.record["sections"][0]["id"], "3.1");
        assert!(legacy(
            r#"{"written_by": "someone else", "format": 1, "files": [], "sections": []}"#
        )
        .is_none());
    }
}
