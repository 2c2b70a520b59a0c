//! Writing result files: through symlinks, straight into special files (a FIFO,
//! `/dev/stdout`), and otherwise atomically (a temporary beside the target, then a rename),
//! several files together so that no mix of old and new is left behind.

use crate::temps::{self, Temp};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Where a write lands once symlinks are followed.
enum Target {
    /// A regular file, or nothing yet: written by temporary and rename.
    File(PathBuf),
    /// A FIFO, a device or a socket: written in place, never renamed over.
    Special(PathBuf),
}

/// Follows `path` through symlinks (up to 40) to the file a write should reach.
fn resolve(path: &Path) -> Result<Target, String> {
    // What the kernel reaches (also through `/proc/self/fd` links to pipes).
    if let Ok(m) = std::fs::metadata(path) {
        if m.is_dir() {
            return Err(format!("{}: is a directory, not a file", path.display()));
        }
        if !m.is_file() {
            return Ok(Target::Special(path.to_path_buf()));
        }
    }
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        let meta = match std::fs::symlink_metadata(&p) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Target::File(p)),
            Err(e) => return Err(format!("{}: cannot write: {e}", path.display())),
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            let link = std::fs::read_link(&p).map_err(|e| format!("{}: {e}", path.display()))?;
            p = match p.parent() {
                Some(dir) if link.is_relative() => dir.join(link),
                _ => link,
            };
        } else if kind.is_dir() {
            return Err(format!("{}: is a directory, not a file", path.display()));
        } else if kind.is_file() {
            return Ok(Target::File(p));
        } else {
            return Ok(Target::Special(p));
        }
    }
    Err(format!("{}: too many levels of symlinks", path.display()))
}

/// Writes one file; see [`write_files`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    write_files(&[(path, bytes)])
}

/// Writes every `(path, bytes)`: regular files first to temporaries beside them, then all
/// renamed into place at once (an error or a signal before that leaves every old file as
/// it was and no temporary behind); special files are written straight into. A symlink is
/// written through, and an existing file keeps its permissions.
pub fn write_files(files: &[(&Path, &[u8])]) -> Result<(), String> {
    let mut staged: Vec<(Temp, PathBuf)> = Vec::new();
    let mut special: Vec<(PathBuf, &[u8], &Path)> = Vec::new();
    for (path, bytes) in files {
        match resolve(path)? {
            Target::Special(p) => special.push((p, bytes, path)),
            Target::File(p) => staged.push((stage(&p, bytes, path)?, p)),
        }
    }
    for (p, bytes, shown) in special {
        let res = std::fs::OpenOptions::new()
            .write(true)
            .open(&p)
            .and_then(|mut f| f.write_all(bytes).and_then(|()| f.flush()));
        match res {
            Ok(()) => {}
            // A reader that went away (`| head`) is the reader's choice, not an error.
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
            Err(e) => return Err(format!("{}: cannot write: {e}", shown.display())),
        }
    }
    temps::critical(|registry| {
        for (tmp, target) in &staged {
            std::fs::rename(tmp.path(), target)
                .map_err(|e| format!("{}: cannot write: {e}", target.display()))?;
            registry.retain(|p| p != tmp.path());
        }
        Ok(())
    })
}

/// Writes `bytes` to a fresh temporary beside `target`, synced, with `target`'s permissions.
fn stage(target: &Path, bytes: &[u8], shown: &Path) -> Result<Temp, String> {
    let dir = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| format!("{}: names no file", shown.display()))?;
    temps::remove_stale_files(dir, &name);
    let tmp = Temp::new(dir.join(temps::name_for(&name, "tmp")));
    let res = (|| {
        let mut f = std::fs::File::create(tmp.path())?;
        f.write_all(bytes)?;
        if let Ok(meta) = std::fs::metadata(target) {
            f.set_permissions(meta.permissions())?;
        }
        f.sync_all()
    })();
    res.map_err(|e| format!("{}: cannot write: {e}", shown.display()))?;
    Ok(tmp)
}

/// Per-step CSV of operating points: shared with the Python package.
pub use api::trajectory::trajectory_csv;

/// Writes one line to stdout. If stdout is closed (a pipe into `head`), the process exits
/// quietly with success, as command-line tools do.
pub fn say(line: &str) {
    let mut out = std::io::stdout().lock();
    if writeln!(out, "{line}").and_then(|()| out.flush()).is_err() {
        std::process::exit(0);
    }
}
