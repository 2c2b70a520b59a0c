//! Output directories: where one is, whether the command that runs may write it (one rule
//! for every command: a folder that is new, empty or its own earlier output), and the swap
//! that puts a new output in place atomically.

use crate::error::{Blocked, OutputError};
use crate::owner::{self, Manifest, Owner, Record, RECORDS};
use crate::stale::parent_of;
use crate::temps::{self, Kind, Temp};
use std::path::{Path, PathBuf};

/// The command writing a folder, as its messages name it.
#[derive(Debug, Clone, Copy)]
pub struct Command<'a> {
    /// The command, as a manifest records it (`study`, `accelerate`, `sweep`).
    pub name: &'a str,
    /// Its output option (`--out`; the Python package's `out=`).
    pub option: &'a str,
    /// The option that replaces a folder it did not write, if the command has one.
    pub force: Option<&'a str>,
}

/// An output directory the user gave, against the current directory. It must name a
/// directory (not end in `..`), and what exists of its parent is resolved, so `X/.` and
/// `a/b/..` cannot reach beyond what they name; a symlink to a directory leads to it (the
/// directory is the output, the link stays). Nothing is created.
pub fn resolve(arg: &Path, option: &str) -> Result<PathBuf, OutputError> {
    let abs = std::path::absolute(arg).map_err(|e| OutputError::io(arg, "cannot resolve", e))?;
    let (Some(parent), Some(name)) = (abs.parent(), abs.file_name()) else {
        return Err(OutputError::NoDirName {
            option: option.to_string(),
            path: arg.to_path_buf(),
        });
    };
    let out = crate::clash::real_path(parent).join(name);
    match std::fs::symlink_metadata(&out) {
        Ok(m) if m.file_type().is_symlink() => Ok(crate::clash::real_path(&out)),
        _ => Ok(out),
    }
}

/// What an existing output holds, for a command that replaces it whole.
#[derive(Debug)]
pub enum Existing {
    /// No directory, or an empty one.
    Nothing,
    /// The command's own earlier output, every file in it listed in its manifest.
    Ours(Manifest),
    /// Anything else, replaced because the user passed the command's force option; who
    /// wrote it, if this program did.
    Forced(Option<Owner>),
}

/// Every file under `dir` (symlinks count as files), as sorted paths relative to it.
pub fn list_files(dir: &Path) -> std::io::Result<Vec<String>> {
    let mut out = Vec::new();
    walk(dir, Path::new(""), &mut out)?;
    out.sort();
    Ok(out)
}

fn walk(dir: &Path, rel: &Path, out: &mut Vec<String>) -> std::io::Result<()> {
    for e in std::fs::read_dir(dir)? {
        let e = e?;
        let rel = rel.join(e.file_name());
        if e.file_type()?.is_dir() {
            walk(&e.path(), &rel, out)?;
        } else {
            out.push(rel.to_string_lossy().into_owned());
        }
    }
    Ok(())
}

/// What `dir` is: `None` if it does not exist, else its files and records.
fn look(dir: &Path, cmd: &Command<'_>) -> Result<Option<(Vec<String>, Record)>, OutputError> {
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => {}
        Ok(_) => {
            return Err(OutputError::NotADirectory {
                path: dir.to_path_buf(),
                command: cmd.name.to_string(),
                option: cmd.option.to_string(),
            })
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(OutputError::io(dir, "cannot read", e)),
    }
    let files = list_files(dir).map_err(|e| OutputError::io(dir, "cannot read", e))?;
    if files.is_empty() {
        return Ok(Some((files, Record::None)));
    }
    let record = owner::identify(dir).map_err(|u| OutputError::BadManifest {
        path: dir.join(u.file),
        detail: u.detail,
        option: cmd.option.to_string(),
        force: cmd.force.map(str::to_string),
    })?;
    Ok(Some((files, record)))
}

fn in_the_way(
    dir: &Path,
    file: &str,
    by: Option<Owner>,
    added: bool,
    cmd: &Command<'_>,
) -> OutputError {
    OutputError::InTheWay(Box::new(Blocked {
        dir: dir.to_path_buf(),
        file: file.to_string(),
        by,
        added,
        command: cmd.name.to_string(),
        option: cmd.option.to_string(),
        force: cmd.force.map(str::to_string),
    }))
}

/// The first file of `files` that is not a record of ours.
fn first_file(files: &[String]) -> &str {
    files
        .iter()
        .find(|f| !RECORDS.contains(&f.as_str()))
        .or(files.first())
        .map_or("", String::as_str)
}

/// Decides whether `cmd` may replace `out` whole: yes if it is missing or empty, or an
/// earlier output of the same command holding only what its manifest lists, or with
/// `force`; `pre_manifest` accepts folders of the command from before manifests (by their
/// layout). Otherwise an error names the file in the way and who wrote the folder.
pub fn check_replace(
    out: &Path,
    cmd: &Command<'_>,
    force: bool,
    pre_manifest: &dyn Fn(&[String]) -> bool,
) -> Result<Existing, OutputError> {
    let Some((files, record)) = look(out, cmd)? else {
        return Ok(Existing::Nothing);
    };
    if files.is_empty() {
        return Ok(Existing::Nothing);
    }
    let by = record.owner().cloned();
    let err = match record {
        Record::Manifest(m) if m.written_by.command == cmd.name => {
            let added = files
                .iter()
                .find(|f| !RECORDS.contains(&f.as_str()) && !m.files.contains(f));
            match added {
                None => return Ok(Existing::Ours(m)),
                Some(f) => in_the_way(out, f, by.clone(), true, cmd),
            }
        }
        Record::None if pre_manifest(&files) => return Ok(Existing::Nothing),
        _ => in_the_way(out, first_file(&files), by.clone(), false, cmd),
    };
    if force {
        Ok(Existing::Forced(by))
    } else {
        Err(err)
    }
}

/// Decides whether `cmd` may add to `dir` (a command that resumes and deletes nothing, the
/// sweep's): `Ok(false)` if it is missing or empty, `Ok(true)` if a command of `family`
/// wrote it (the caller then compares its own record), else an error naming the file in the
/// way and who wrote the folder.
pub fn check_add(dir: &Path, cmd: &Command<'_>, family: &[&str]) -> Result<bool, OutputError> {
    let Some((files, record)) = look(dir, cmd)? else {
        return Ok(false);
    };
    if files.is_empty() {
        return Ok(false);
    }
    match record.owner() {
        Some(o) if family.contains(&o.command.as_str()) => Ok(true),
        by => Err(in_the_way(dir, first_file(&files), by.cloned(), false, cmd)),
    }
}

fn name_of(out: &Path) -> String {
    out.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into())
}

/// A fresh, empty temporary directory beside `out` (its parents created), removed on error
/// or signal; what killed runs left beside `out` is cleaned first.
pub fn temp_beside(out: &Path) -> Result<Temp, OutputError> {
    let parent = parent_of(out);
    std::fs::create_dir_all(parent).map_err(|e| OutputError::io(parent, "cannot create", e))?;
    crate::stale::clean_beside(out);
    let tmp = Temp::new(parent.join(temps::name_for(&name_of(out), Kind::Tmp)));
    let _ = std::fs::remove_dir_all(tmp.path());
    std::fs::create_dir(tmp.path()).map_err(|e| OutputError::io(tmp.path(), "cannot create", e))?;
    Ok(tmp)
}

/// Puts the finished `tmp` in place of `out`: the old output is renamed aside, the new one
/// renamed in, then the old one deleted. At every instant one complete output exists under
/// `out` or, killed between the two renames, aside (and the next run puts it back).
pub fn swap(tmp: Temp, out: &Path) -> Result<(), OutputError> {
    let aside = parent_of(out).join(temps::name_for(&name_of(out), Kind::Old));
    let had_old = std::fs::symlink_metadata(out).is_ok();
    let old = temps::critical(|registry| {
        if had_old {
            // Journaled before the rename, so a kill right after it still finds the old output.
            registry.add(&aside);
            if let Err(e) = std::fs::rename(out, &aside) {
                registry.forget(&aside);
                return Err(OutputError::io(out, "cannot move aside", e));
            }
        }
        if let Err(e) = std::fs::rename(tmp.path(), out) {
            if had_old {
                let _ = std::fs::rename(&aside, out);
                registry.forget(&aside);
            }
            return Err(OutputError::io(
                out,
                "cannot put the new output in place",
                e,
            ));
        }
        registry.forget(tmp.path());
        Ok(had_old.then(|| aside.clone()))
    })?;
    if let Some(old) = old {
        // Registered above: removed here, or by a signal handler if interrupted now.
        drop(Temp::adopt(old));
    }
    Ok(())
}
