//! The paths of one run, compared before anything runs: every output resolved (symlinks
//! followed, hard links caught by device and inode) and checked against every input and
//! every other output, so that no output lands on an input, two outputs on one file, or an
//! output directory over an input. Special files (a FIFO, `/dev/stdout`) are written into,
//! never replaced, and take part in no clash.

use crate::error::OutputError;
use std::path::{Path, PathBuf};

/// Follows `path` (against the current directory) through every symlink to where it leads;
/// the part that does not exist yet is kept as written, below its deepest existing ancestor.
pub fn real_path(path: &Path) -> PathBuf {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    follow(&abs, 40)
}

fn follow(abs: &Path, depth: u32) -> PathBuf {
    if let Ok(p) = abs.canonicalize() {
        return p;
    }
    // A dangling symlink leads where a write through it would create the file.
    if let Ok(link) = std::fs::read_link(abs) {
        if depth > 0 {
            let next = match abs.parent() {
                Some(dir) if link.is_relative() => dir.join(link),
                _ => link,
            };
            return follow(&next, depth - 1);
        }
    }
    match (abs.parent(), abs.file_name()) {
        (Some(parent), Some(name)) => follow(parent, depth).join(name),
        _ => abs.to_path_buf(),
    }
}

/// Device and inode of what `path` leads to, where it exists.
pub fn file_id(path: &Path) -> Option<(u64, u64)> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        None
    }
}

/// How a run uses a path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    /// A file it reads.
    Input,
    /// A directory it reads (a shard to merge, the repository's `studies/`).
    InputDir,
    /// A file it writes.
    Output,
    /// A directory it replaces whole (the study, `accelerate`).
    WholeDir,
    /// A directory it writes named files into and never deletes from (a sweep).
    AddDir,
}

#[derive(Debug, Clone)]
struct Entry {
    shown: String,
    role: Role,
    real: PathBuf,
    id: Option<(u64, u64)>,
    special: bool,
}

/// Every path a run reads and writes, each named as the user gave it (`--vehicle v.json`).
#[derive(Debug, Clone, Default)]
pub struct RunPaths {
    entries: Vec<Entry>,
}

impl RunPaths {
    /// No paths yet.
    pub fn new() -> Self {
        Self::default()
    }

    fn add(&mut self, shown: String, path: &Path, role: Role) -> &mut Self {
        let real = real_path(path);
        let meta = std::fs::metadata(&real).ok();
        let special = meta.as_ref().is_some_and(|m| !m.is_file() && !m.is_dir());
        self.entries.push(Entry {
            shown,
            role,
            id: file_id(&real),
            real,
            special,
        });
        self
    }

    /// A file the run reads, shown as `shown` (`--vehicle v.json`, `part \`engine\` of
    /// --vehicle v.json (../parts/e.json)`).
    pub fn input(&mut self, shown: impl Into<String>, path: &Path) -> &mut Self {
        self.add(shown.into(), path, Role::Input)
    }

    /// A directory the run reads.
    pub fn input_dir(&mut self, shown: impl Into<String>, path: &Path) -> &mut Self {
        self.add(shown.into(), path, Role::InputDir)
    }

    /// A file the run writes.
    pub fn output(&mut self, shown: impl Into<String>, path: &Path) -> &mut Self {
        self.add(shown.into(), path, Role::Output)
    }

    /// A directory the run replaces whole: it may hold no input, lie in no input directory,
    /// and overlap no other output.
    pub fn output_dir(&mut self, shown: impl Into<String>, path: &Path) -> &mut Self {
        self.add(shown.into(), path, Role::WholeDir)
    }

    /// A directory the run adds files to and deletes nothing from: it may hold no input file
    /// and be no input directory (an input directory inside it is fine: the job directory of
    /// `sweep --slurm` holds the shards its merge reads).
    pub fn output_dir_additive(&mut self, shown: impl Into<String>, path: &Path) -> &mut Self {
        self.add(shown.into(), path, Role::AddDir)
    }

    /// The first clash, as an error naming both paths; `Ok` if there is none.
    pub fn check(&self) -> Result<(), OutputError> {
        for (i, out) in self.entries.iter().enumerate() {
            if out.special || !is_output(out.role) {
                continue;
            }
            for (j, other) in self.entries.iter().enumerate() {
                if i == j || other.special {
                    continue;
                }
                if let Some((relation, why)) = relation(out, other) {
                    return Err(OutputError::Clash {
                        output: out.shown.clone(),
                        relation: relation.into(),
                        other: other.shown.clone(),
                        why: why.into(),
                    });
                }
            }
        }
        Ok(())
    }
}

fn is_output(r: Role) -> bool {
    matches!(r, Role::Output | Role::WholeDir | Role::AddDir)
}

fn same(a: &Entry, b: &Entry) -> bool {
    a.real == b.real || (a.id.is_some() && a.id == b.id)
}

/// Whether `inner` lies strictly below `dir`.
fn below(inner: &Entry, dir: &Entry) -> bool {
    inner.real != dir.real && inner.real.starts_with(&dir.real)
}

const OWN_PATH: &str = "give each output its own path";

/// How output `out` meets `other`, if it does: the relation and why it is refused.
fn relation(out: &Entry, other: &Entry) -> Option<(&'static str, &'static str)> {
    use Role::{AddDir, Input, InputDir, Output, WholeDir};
    let dir = |r: Role| matches!(r, WholeDir | AddDir);
    match (out.role, other.role) {
        (Output, Input) if same(out, other) => {
            Some(("is the same file as", "an output may not replace an input"))
        }
        (Output, Output) if same(out, other) => Some(("is the same file as", OWN_PATH)),
        (Output, r) if dir(r) && (same(out, other) || below(out, other)) => {
            Some(("lies in", OWN_PATH))
        }
        (o, r) if dir(o) && dir(r) && (same(out, other) || below(out, other)) => {
            Some(("overlaps", OWN_PATH))
        }
        (o, Input | InputDir) if dir(o) && same(out, other) => Some((
            "is the same path as",
            "write the output into a directory of its own",
        )),
        (o, Input) if dir(o) && below(other, out) => Some((
            "holds",
            "an output directory may hold no input (choose another directory for it)",
        )),
        (WholeDir, InputDir) if below(other, out) => Some((
            "holds",
            "an output directory is replaced whole, so it may hold no input",
        )),
        (WholeDir, InputDir) if below(out, other) => Some((
            "lies in",
            "an output directory is replaced whole, so it may not lie in an input directory",
        )),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_path_below_a_symlinked_directory_resolves_through_the_link() {
        let t = test_support::TempDir::new("outputs-real-path");
        std::fs::create_dir_all(t.0.join("real")).unwrap();
        std::os::unix::fs::symlink(t.0.join("real"), t.0.join("link")).unwrap();
        let real = t.0.join("real").canonicalize().unwrap();
        assert_eq!(
            real_path(&t.0.join("link/new/x.csv")),
            real.join("new/x.csv")
        );
        std::os::unix::fs::symlink("gone.csv", t.0.join("real/dangling")).unwrap();
        assert_eq!(real_path(&t.0.join("link/dangling")), real.join("gone.csv"));
    }
}
