//! The journal of a process's temporaries: a file `PID-START` in the state directory
//! (`$XDG_STATE_HOME/hybrid-ems/temps`, else `~/.local/state/hybrid-ems/temps`; never in the
//! repository) listing, one JSON string a line, every temporary it made while it had any. It
//! exists only while the process holds a temporary; one left behind belongs to a killed
//! process, and the next run of any command cleans what it lists ([`crate::clean_journals`]).

use crate::process;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The directory of the journals, if the environment names a home or a state directory.
pub fn state_dir() -> Option<PathBuf> {
    let xdg = std::env::var_os("XDG_STATE_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute());
    let base = match xdg {
        Some(p) => p,
        None => PathBuf::from(std::env::var_os("HOME").filter(|h| !h.is_empty())?)
            .join(".local")
            .join("state"),
    };
    Some(base.join("hybrid-ems").join("temps"))
}

/// This process's journal, open for appending.
#[derive(Debug)]
pub(crate) struct Journal {
    file: std::fs::File,
    path: PathBuf,
}

impl Journal {
    /// Opens (creates) this process's journal; `None` where there is no state directory, it
    /// cannot be written, or this process's start time is unknown (its journal could not be
    /// told from a later process's of the same PID). Temporaries are then cleaned only beside
    /// the paths later runs write.
    pub(crate) fn open() -> Option<Self> {
        let me = process::this();
        let dir = state_dir()?;
        std::fs::create_dir_all(&dir).ok()?;
        let path = dir.join(format!("{}-{}", me.pid, me.start?));
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .ok()?;
        Some(Self { file, path })
    }

    /// Adds `path` (made absolute); a path that is not UTF-8 is left out.
    pub(crate) fn append(&mut self, path: &Path) {
        let Ok(abs) = std::path::absolute(path) else {
            return;
        };
        if let Some(text) = abs.to_str() {
            let line = serde_json::Value::String(text.to_string()).to_string();
            let _ = writeln!(self.file, "{line}");
        }
    }

    /// Removes the journal: the process holds no temporary any more.
    pub(crate) fn close(self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// The owner of a journal named `name` (`PID-START`), if it is one.
pub(crate) fn owner(name: &str) -> Option<process::Process> {
    let (pid, start) = name.split_once('-')?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    if !(digits(pid) && digits(start)) {
        return None;
    }
    Some(process::Process {
        pid: pid.parse().ok()?,
        start: Some(start.parse().ok()?),
    })
}

/// The paths a journal lists.
pub(crate) fn entries(path: &Path) -> Vec<PathBuf> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .filter_map(|l| serde_json::from_str::<String>(l).ok())
        .map(PathBuf::from)
        .collect()
}
