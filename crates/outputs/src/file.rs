//! Writing result files: through symlinks, straight into special files (a FIFO,
//! `/dev/stdout`), and otherwise atomically (a temporary beside the target, then a rename),
//! several files together so that no mix of old and new is left behind.

use crate::error::OutputError;
use crate::stale::{clean_beside, parent_of};
use crate::temps::{self, Kind, Temp};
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
fn resolve(path: &Path) -> Result<Target, OutputError> {
    // What the kernel reaches (also through `/proc/self/fd` links to pipes).
    if let Ok(m) = std::fs::metadata(path) {
        if m.is_dir() {
            return Err(OutputError::IsADirectory { path: path.into() });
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
            Err(e) => return Err(OutputError::io(path, "cannot write", e)),
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            let link =
                std::fs::read_link(&p).map_err(|e| OutputError::io(path, "cannot write", e))?;
            p = match p.parent() {
                Some(dir) if link.is_relative() => dir.join(link),
                _ => link,
            };
        } else if kind.is_dir() {
            return Err(OutputError::IsADirectory { path: path.into() });
        } else if kind.is_file() {
            return Ok(Target::File(p));
        } else {
            return Ok(Target::Special(p));
        }
    }
    Err(OutputError::SymlinkLoop { path: path.into() })
}

/// Writes one file; see [`write_files`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_files(&[(path, bytes)])
}

/// Writes every `(path, bytes)`: regular files first to temporaries beside them, then all
/// renamed into place at once (an error or a signal before that leaves every old file as
/// it was and no temporary behind); special files are written straight into. A symlink is
/// written through, and an existing file keeps its permissions. Two paths that reach one
/// file are refused before anything is written.
pub fn write_files(files: &[(&Path, &[u8])]) -> Result<(), OutputError> {
    let mut regular: Vec<(PathBuf, &[u8], &Path)> = Vec::new();
    let mut special: Vec<(PathBuf, &[u8], &Path)> = Vec::new();
    for (path, bytes) in files {
        match resolve(path)? {
            Target::Special(p) => special.push((p, bytes, path)),
            Target::File(p) => regular.push((p, bytes, path)),
        }
    }
    for (i, (a, _, shown)) in regular.iter().enumerate() {
        if let Some((_, _, other)) = regular[..i].iter().find(|(b, _, _)| same_file(a, b)) {
            return Err(OutputError::Clash {
                output: other.display().to_string(),
                relation: "is the same file as".into(),
                other: shown.display().to_string(),
                why: "two outputs of one run; give each its own path".into(),
            });
        }
    }
    let mut staged: Vec<(Temp, PathBuf)> = Vec::new();
    for (p, bytes, shown) in regular {
        staged.push((stage(&p, bytes, shown)?, p));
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
            Err(e) => return Err(OutputError::io(shown, "cannot write", e)),
        }
    }
    temps::critical(|registry| {
        for (tmp, target) in &staged {
            std::fs::rename(tmp.path(), target)
                .map_err(|e| OutputError::io(target, "cannot write", e))?;
            registry.forget(tmp.path());
        }
        Ok(())
    })
}

/// Whether two target paths (symlinks followed) are one file: one path, or one inode.
fn same_file(a: &Path, b: &Path) -> bool {
    let real = |p: &Path| crate::clash::real_path(p);
    if real(a) == real(b) {
        return true;
    }
    matches!(
        (crate::clash::file_id(a), crate::clash::file_id(b)),
        (Some(x), Some(y)) if x == y
    )
}

/// Writes `bytes` to a fresh temporary beside `target`, synced, with `target`'s permissions.
fn stage(target: &Path, bytes: &[u8], shown: &Path) -> Result<Temp, OutputError> {
    let dir = parent_of(target);
    std::fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, "cannot create", e))?;
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| OutputError::NoFileName {
            path: shown.to_path_buf(),
        })?;
    clean_beside(target);
    let tmp = Temp::new(dir.join(temps::name_for(&name, Kind::Tmp)));
    let res = (|| {
        let mut f = std::fs::File::create(tmp.path())?;
        f.write_all(bytes)?;
        if let Ok(meta) = std::fs::metadata(target) {
            f.set_permissions(meta.permissions())?;
        }
        f.sync_all()
    })();
    res.map_err(|e| OutputError::io(shown, "cannot write", e))?;
    Ok(tmp)
}
