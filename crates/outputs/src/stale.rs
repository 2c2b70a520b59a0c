//! What killed runs left: temporaries of this program whose process is gone, found beside a
//! path about to be written or through the journals of dead processes. A new output being
//! written is removed; an old output moved aside is put back if no output took its place,
//! else removed. Temporaries of a live process are never touched.

use crate::journal;
use crate::process;
use crate::temps::{self, Kind, TempName};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// Where notes of what was cleaned go: a front end's printer, else a queue.
static SINK: OnceLock<fn(&str)> = OnceLock::new();
static QUEUE: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// Sends every later note (`removed X left by a killed run`, `put back D`) to `print` as it
/// happens (the CLI prints them on stderr); without it they queue for [`take_notes`].
pub fn set_note_sink(print: fn(&str)) {
    let _ = SINK.set(print);
}

/// The notes queued since the last call (the Python package turns them into warnings).
pub fn take_notes() -> Vec<String> {
    std::mem::take(
        &mut *QUEUE
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner),
    )
}

fn note(text: String) {
    match SINK.get() {
        Some(print) => print(&text),
        None => QUEUE
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .push(text),
    }
}

/// Deals with one dead process's temporary at `path`.
fn settle(path: &Path, t: &TempName) {
    let target = path.with_file_name(&t.name);
    if t.kind == Kind::Old && std::fs::symlink_metadata(&target).is_err() {
        if std::fs::rename(path, &target).is_ok() {
            note(format!(
                "put back {} (an earlier run was killed while replacing it)",
                target.display()
            ));
        }
    } else if temps::remove(path) {
        note(format!("removed {} left by a killed run", path.display()));
    }
}

/// The directory `path` is in (`.` for a bare name).
pub(crate) fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Cleans what dead runs left beside `path`: their temporaries of its name, of any kind, files
/// and directories, with or without a manifest inside.
pub fn clean_beside(path: &Path) {
    let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return;
    };
    let Ok(entries) = std::fs::read_dir(parent_of(path)) else {
        return;
    };
    for e in entries.flatten() {
        let entry = e.file_name().to_string_lossy().into_owned();
        if let Some(t) = temps::parse(&entry).filter(|t| t.name == name) {
            if !process::alive(t.owner) {
                settle(&e.path(), &t);
            }
        }
    }
}

/// Cleans what the journals of dead processes list, wherever it is, and removes those
/// journals. Only entries named as that process's temporaries are touched, so a journal
/// edited by hand cannot lead to anything else.
pub fn clean_journals() {
    let Some(dir) = journal::state_dir() else {
        return;
    };
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(owner) = journal::owner(&name) else {
            continue;
        };
        if process::alive(owner) {
            continue;
        }
        let listed: Vec<PathBuf> = journal::entries(&e.path());
        // Old outputs last: a new output of the same run is removed before one is put back.
        let mut found: Vec<(PathBuf, TempName)> = listed
            .into_iter()
            .filter_map(|p| {
                let t = temps::parse(&p.file_name()?.to_string_lossy())?;
                (t.owner == owner && std::fs::symlink_metadata(&p).is_ok()).then_some((p, t))
            })
            .collect();
        found.sort_by(|(a, s), (b, t)| (s.kind == Kind::Old, a).cmp(&(t.kind == Kind::Old, b)));
        found.dedup_by(|a, b| a.0 == b.0);
        for (p, t) in &found {
            settle(p, t);
        }
        let _ = std::fs::remove_file(e.path());
    }
}
