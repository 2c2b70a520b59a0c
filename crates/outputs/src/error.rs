//! Why an output cannot be written: each error names the path, and where a user's file is in
//! the way, the file, who wrote the folder and what to do instead.

use crate::owner::Owner;
use std::path::PathBuf;

/// An output that cannot be written, or may not be.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file or directory could not be read, created, written or renamed.
    #[error("{}: {action}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// What was tried (`cannot write`, `cannot move aside`).
        action: &'static str,
        /// Why it failed.
        #[source]
        source: std::io::Error,
    },
    /// A file was to be written where a directory is.
    #[error("{}: is a directory, not a file", path.display())]
    IsADirectory {
        /// The path.
        path: PathBuf,
    },
    /// Symlinks that lead nowhere in 40 steps.
    #[error("{}: too many levels of symlinks", path.display())]
    SymlinkLoop {
        /// The path as given.
        path: PathBuf,
    },
    /// A path that names no file (`/`, `..`).
    #[error("{}: names no file", path.display())]
    NoFileName {
        /// The path as given.
        path: PathBuf,
    },
    /// An output directory given as `..` or `/`, which names no directory of its own.
    #[error(
        "{option} {}: names no directory of its own (it ends in `..` or is the root); \
         name the directory itself",
        path.display()
    )]
    NoDirName {
        /// The option (`--out`).
        option: String,
        /// The path as given.
        path: PathBuf,
    },
    /// An output directory's path is taken by something that is not a directory.
    #[error(
        "{}: exists and is not a directory; `{command}` writes a directory (choose another {option})",
        path.display()
    )]
    NotADirectory {
        /// The path.
        path: PathBuf,
        /// The command writing it.
        command: String,
        /// Its output option (`--out`).
        option: String,
    },
    /// A manifest of ours that does not parse: the folder's owner cannot be told.
    #[error(
        "{}: unreadable manifest ({detail}); the folder is left as it is (choose another {option}{})",
        path.display(),
        force.as_ref().map(|f| format!(", or pass {f} to replace it whole")).unwrap_or_default()
    )]
    BadManifest {
        /// The manifest file.
        path: PathBuf,
        /// Why it does not parse.
        detail: String,
        /// The output option (`--out`).
        option: String,
        /// The option that replaces anyway, if the command has one.
        force: Option<String>,
    },
    /// The folder holds a file the command may not replace.
    #[error("{0}")]
    InTheWay(Box<Blocked>),
    /// Two paths of one run that meet: an output on an input, two outputs on one file, an
    /// input inside an output directory.
    #[error("{output} {relation} {other}: {why}; nothing was written")]
    Clash {
        /// The output, as the option and path given (`--trajectory v.json`).
        output: String,
        /// How they meet (`is the same file as`).
        relation: String,
        /// The other path, as the option (or part reference) and path given.
        other: String,
        /// Why that is refused.
        why: String,
    },
}

/// A folder the command that runs may not write: the file in the way and who wrote it.
#[derive(Debug, Clone, PartialEq)]
pub struct Blocked {
    /// The output directory.
    pub dir: PathBuf,
    /// The first file in the way, relative to `dir`.
    pub file: String,
    /// Who wrote the folder, if a command of this program did.
    pub by: Option<Owner>,
    /// Whether `file` was added to a folder of `by` (true) or the folder is `by`'s (false).
    pub added: bool,
    /// The command that runs.
    pub command: String,
    /// Its output option (`--out`).
    pub option: String,
    /// The option that replaces anyway, if the command has one.
    pub force: Option<String>,
}

impl std::fmt::Display for Blocked {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let whose = match &self.by {
            None => "which this program did not write (no manifest)".to_string(),
            Some(o) if self.added => format!("which {o} did not write"),
            Some(o) => format!("in a folder written by {o}"),
        };
        let command = &self.command;
        let rule = match self.force {
            Some(_) => format!("`{command}` replaces only its own output"),
            None => format!(
                "`{command}` writes only into a new or empty directory or one it wrote itself, \
                 and deletes nothing"
            ),
        };
        let instead = match &self.force {
            Some(f) => format!(", or pass {f} to replace it whole"),
            None => String::new(),
        };
        write!(
            f,
            "{}: holds `{}`, {whose}; {rule}. Choose a new or empty directory for {}{instead}",
            self.dir.display(),
            self.file,
            self.option
        )
    }
}

impl OutputError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, action: &'static str, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            action,
            source,
        }
    }
}
