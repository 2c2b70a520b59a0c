//! Writing what a run produces without ever destroying what a user keeps: who may replace an
//! output folder (its manifest names the command that wrote it), atomic replacement of files
//! and folders, the paths of a run checked against each other before anything runs, and the
//! temporaries of killed runs cleaned by the next run of any command.
//!
//! Shared by the CLI (`xtask`), the sweep and the Python package, so one rule holds for all:
//!
//! - A command writes a folder only if it is new, empty or its own earlier output
//!   ([`check_replace`] for commands that replace it whole, [`check_add`] for the sweep, which
//!   adds to it and deletes nothing); anything else is refused with the file in the way and
//!   the command that wrote the folder, or with the command's `--force` replaced whole.
//! - A replacement is built beside the target and renamed into place ([`write_files`],
//!   [`temp_beside`] and [`swap`]); special files are written into, never renamed over.
//! - Every temporary is registered ([`Temp`]) and journaled in the state directory
//!   ([`state_dir`]); a front end's signal handler calls [`remove_all`], and the next run of
//!   any command calls [`clean_journals`], which removes a dead process's temporaries and puts
//!   back an old output moved aside if nothing took its place. [`clean_beside`] does the same
//!   for what lies beside a path about to be written, journaled or not.
//! - [`RunPaths`] compares every output of a run with every input and every other output.

mod clash;
mod dir;
mod error;
mod file;
mod journal;
mod owner;
mod process;
mod stale;
mod temps;

pub use clash::{file_id, real_path, RunPaths};
pub use dir::{
    check_add, check_replace, list_files, resolve as resolve_dir, swap, temp_beside, Command,
    Existing,
};
pub use error::{Blocked, OutputError};
pub use file::{write_atomic, write_files};
pub use journal::state_dir;
pub use owner::{
    identify, Manifest, Owner, Record, Unreadable, LEGACY_MANIFEST, MANIFEST, RECORDS, SWEEP_MARKER,
};
pub use process::{alive, Process};
pub use stale::{clean_beside, clean_journals, set_note_sink, take_notes};
pub use temps::{
    critical, name_for, parse as parse_temp_name, remove_all, Kind, Registry, Temp, TempName, TAG,
};
