//! This process's temporaries: registered while they exist and journaled in the state
//! directory (so the next run of any command cleans them if this process is killed), removed
//! when dropped, and all at once by [`remove_all`] from a front end's signal handler.

use crate::journal::Journal;
use crate::process::{self, Process};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// The tag in every temporary name: `.NAME.tmp-hybrid-ems-PID-START` (`.old-` for an old
/// output moved aside during a swap; names before start times were recorded end at PID).
pub const TAG: &str = "-hybrid-ems-";

/// What a temporary is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A new output being written.
    Tmp,
    /// An old output moved aside while the new one is put in its place.
    Old,
}

impl Kind {
    fn as_str(self) -> &'static str {
        match self {
            Kind::Tmp => "tmp",
            Kind::Old => "old",
        }
    }
}

/// A temporary's name, read back.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TempName {
    /// The name of the output it stands for (`traj.csv`).
    pub name: String,
    /// What it is.
    pub kind: Kind,
    /// The process that made it.
    pub owner: Process,
}

/// The name of this process's temporary of kind `kind` for the output named `name`.
pub fn name_for(name: &str, kind: Kind) -> String {
    let me = process::this();
    match me.start {
        Some(s) => format!(".{name}.{}{TAG}{}-{s}", kind.as_str(), me.pid),
        None => format!(".{name}.{}{TAG}{}", kind.as_str(), me.pid),
    }
}

fn digits(s: &str) -> bool {
    !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit())
}

/// Reads a directory entry's name as one of this program's temporaries, if it is one.
pub fn parse(entry: &str) -> Option<TempName> {
    let body = entry.strip_prefix('.')?;
    let at = body.rfind(TAG)?;
    let (head, ids) = (&body[..at], &body[at + TAG.len()..]);
    let (name, kind) = match (head.strip_suffix(".tmp"), head.strip_suffix(".old")) {
        (Some(n), _) => (n, Kind::Tmp),
        (_, Some(n)) => (n, Kind::Old),
        _ => return None,
    };
    let (pid, start) = match ids.split_once('-') {
        Some((p, s)) if digits(p) && digits(s) => (p.parse().ok()?, Some(s.parse().ok()?)),
        None if digits(ids) => (ids.parse().ok()?, None),
        _ => return None,
    };
    (!name.is_empty()).then(|| TempName {
        name: name.to_string(),
        kind,
        owner: Process { pid, start },
    })
}

/// The registry: every temporary this process made and has not yet put in place or removed.
#[derive(Debug)]
struct State {
    paths: Vec<PathBuf>,
    journal: Option<Journal>,
}

static STATE: Mutex<State> = Mutex::new(State {
    paths: Vec::new(),
    journal: None,
});

fn lock() -> MutexGuard<'static, State> {
    STATE
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The registry, held: a signal handler calling [`remove_all`] waits until it is let go.
#[derive(Debug)]
pub struct Registry<'a> {
    state: MutexGuard<'a, State>,
}

impl Registry<'_> {
    /// Registers `path` (journaled before it is created, so a kill cannot orphan it).
    pub(crate) fn add(&mut self, path: &Path) {
        let s = &mut *self.state;
        if s.journal.is_none() {
            s.journal = Journal::open();
        }
        if let Some(j) = &mut s.journal {
            j.append(path);
        }
        s.paths.push(path.to_path_buf());
    }

    /// Forgets `path` (put in place or removed); the journal goes with the last temporary.
    /// Whether it was registered.
    pub(crate) fn forget(&mut self, path: &Path) -> bool {
        let s = &mut *self.state;
        let Some(i) = s.paths.iter().position(|p| p == path) else {
            return false;
        };
        s.paths.swap_remove(i);
        if s.paths.is_empty() {
            if let Some(j) = s.journal.take() {
                j.close();
            }
        }
        true
    }
}

/// Runs `f` with the registry held, so renames that belong together are not cut in half by
/// a signal handler's [`remove_all`].
pub fn critical<T>(f: impl FnOnce(&mut Registry<'_>) -> T) -> T {
    let mut r = Registry { state: lock() };
    f(&mut r)
}

/// Removes every registered temporary and the journal, then keeps the registry held so no
/// new temporary is made: for a signal handler, right before the process exits.
pub fn remove_all() {
    let mut s = lock();
    for p in s.paths.drain(..) {
        remove(&p);
    }
    if let Some(j) = s.journal.take() {
        j.close();
    }
    std::mem::forget(s);
}

/// Removes a file, or a directory with everything in it (a symlink itself, not its target).
pub(crate) fn remove(path: &Path) -> bool {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_dir() => std::fs::remove_dir_all(path).is_ok(),
        Ok(_) => std::fs::remove_file(path).is_ok(),
        Err(_) => false,
    }
}

/// A temporary path, removed when dropped unless it was put in place first.
#[derive(Debug)]
pub struct Temp {
    path: PathBuf,
}

impl Temp {
    /// Registers `path` (not yet created) as this process's temporary.
    pub fn new(path: PathBuf) -> Self {
        critical(|r| r.add(&path));
        Self { path }
    }

    /// Takes over `path`, registered already, to remove it when dropped.
    pub(crate) fn adopt(path: PathBuf) -> Self {
        Self { path }
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        // Removed before it is forgotten: the journal, which goes with the last temporary,
        // lists it until it is gone.
        critical(|r| {
            if r.state.paths.contains(&self.path) {
                remove(&self.path);
                r.forget(&self.path);
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_with_and_without_a_start_time() {
        let mine = name_for("traj.csv", Kind::Tmp);
        let t = parse(&mine).unwrap();
        assert_eq!((t.name.as_str(), t.kind), ("traj.csv", Kind::Tmp));
        assert_eq!(t.owner, process::this());
        let old = parse(".out.d.old-hybrid-ems-4194303").unwrap();
        assert_eq!((old.name.as_str(), old.kind), ("out.d", Kind::Old));
        assert_eq!((old.owner.pid, old.owner.start), (4_194_303, None));
        let x = parse(".a-hybrid-ems-b.tmp-hybrid-ems-12-34").unwrap();
        assert_eq!(
            (x.name.as_str(), x.owner.start),
            ("a-hybrid-ems-b", Some(34))
        );
        for foreign in [
            ".traj.csv.tmp4194303",
            "traj.csv.tmp-hybrid-ems-1",
            ".tmp-hybrid-ems-1",
            ".x.tmp-hybrid-ems-+1",
            ".x.new-hybrid-ems-1",
            ".x.tmp-hybrid-ems-1-",
        ] {
            assert!(parse(foreign).is_none(), "{foreign}");
        }
    }
}
