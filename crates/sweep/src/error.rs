//! Why a sweep cannot be read, set up, run, stored or merged.

use std::path::PathBuf;

/// A sweep error: each names the file and the axis, field or design it is about.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The sweep file could not be read or parsed.
    #[error("{file}: {detail}")]
    File {
        /// The sweep file.
        file: String,
        /// What went wrong, with the JSON path.
        detail: String,
    },
    /// An axis is malformed, or one of its values does not make a valid vehicle.
    #[error("{file}: axis `{axis}`: {detail}")]
    Axis {
        /// The sweep file.
        file: String,
        /// The axis name (or `axes[i]` when it has none yet).
        axis: String,
        /// What is wrong.
        detail: String,
    },
    /// Another field is wrong (`cycles[1]`, `methods[0].grid_j`, `designs[3]`).
    #[error("{file}: {field}: {detail}")]
    Field {
        /// The sweep file.
        file: String,
        /// The field.
        field: String,
        /// What is wrong.
        detail: String,
    },
    /// Results could not be read or written.
    #[error("{}: {detail}", path.display())]
    Store {
        /// The file or directory.
        path: PathBuf,
        /// What went wrong.
        detail: String,
    },
    /// An output directory the sweep may not write (another command's folder, a user's
    /// files), or a path of the run on another: the `outputs` crate's message.
    #[error("{0}")]
    Output(String),
    /// Shards that do not add up to one sweep.
    #[error("merge: {0}")]
    Merge(String),
    /// The run was asked to stop between designs (`run_until`).
    #[error(
        "stopped after {done} of {total} designs (the finished ones are kept; a rerun resumes)"
    )]
    Stopped {
        /// Designs finished (now and before).
        done: usize,
        /// Designs of the shard.
        total: usize,
    },
}
