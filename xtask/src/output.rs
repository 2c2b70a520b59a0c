//! The CLI's writing: result files through the `outputs` crate (atomic, through symlinks,
//! into special files; see there), and lines on stdout that end quietly on a closed pipe.

use std::io::Write;
use std::path::Path;

/// Writes one file atomically (`outputs::write_atomic`).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    outputs::write_atomic(path, bytes).map_err(|e| e.to_string())
}

/// Writes files together, all renamed into place at once (`outputs::write_files`).
pub fn write_files(files: &[(&Path, &[u8])]) -> Result<(), String> {
    outputs::write_files(files).map_err(|e| e.to_string())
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

/// The run's inputs as `api::inputs` lists them, for its outputs to be added and checked.
pub fn paths_of(inputs: &[Vec<api::inputs::Input>]) -> outputs::RunPaths {
    let mut paths = outputs::RunPaths::new();
    for (shown, path) in inputs.iter().flatten() {
        paths.input(shown.clone(), path);
    }
    paths
}

/// Refuses, before anything runs, an output file on an input or on another output: the
/// files are the options given (`--trajectory`, `Some(path)`), checked with `paths`' inputs.
pub fn check_files(
    mut paths: outputs::RunPaths,
    files: &[(&str, Option<&Path>)],
) -> Result<(), String> {
    for (option, path) in files {
        if let Some(path) = path {
            paths.output(format!("{option} {}", path.display()), path);
        }
    }
    paths.check().map_err(|e| e.to_string())
}
