//! The CLI's writing: result files through the `outputs` crate (atomic, through symlinks,
//! into special files; see there), and lines on stdout that end quietly on a closed pipe.

use hybrid_ems::{Program, Vehicle};
use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// What the results of this program name in their settings.
pub fn program() -> Program {
    Program::named("hybrid-ems xtask")
}

/// A preset or vehicle file, loaded; its plausibility warnings go to stderr.
pub fn load_vehicle(given: &str) -> Result<Vehicle, String> {
    let v = Vehicle::load(given).map_err(|e| e.to_string())?;
    for w in v.warnings() {
        eprintln!("warning: {w}");
    }
    Ok(v)
}

/// Progress of a long job: a bar on a terminal, a line per tenth elsewhere (`solving: 30 %
/// (354/1180 steps) after 12 s`); nothing at all for a job that is not `big`.
pub struct Progress {
    what: &'static str,
    unit: &'static str,
    big: bool,
    terminal: bool,
    bar: indicatif::ProgressBar,
    started: Instant,
    printed: AtomicUsize,
}

impl Progress {
    /// Progress of `what` (`solving`) counted in `unit` (`steps`).
    pub fn new(what: &'static str, unit: &'static str, big: bool) -> Self {
        let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
        let bar = indicatif::ProgressBar::new(0);
        if big && terminal {
            bar.set_style(
                indicatif::ProgressStyle::with_template(&format!(
                    "{what} {{bar:40}} {{pos}}/{{len}} {unit} {{elapsed}}/{{eta}}"
                ))
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
        } else {
            bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
        }
        Self {
            what,
            unit,
            big,
            terminal,
            bar,
            started: Instant::now(),
            printed: AtomicUsize::new(0),
        }
    }

    /// `done` of `total`.
    pub fn tick(&self, done: usize, total: usize) {
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
        let n = total.max(1);
        let tenth = done * 10 / n;
        if self.big && !self.terminal && self.printed.fetch_max(tenth, Ordering::Relaxed) < tenth {
            eprintln!(
                "{}: {} % ({done}/{n} {}) after {:.0} s",
                self.what,
                tenth * 10,
                self.unit,
                self.started.elapsed().as_secs_f64()
            );
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Writes one file atomically (`outputs::write_atomic`).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    outputs::write_atomic(path, bytes).map_err(|e| e.to_string())
}

/// Writes files together, all renamed into place at once (`outputs::write_files`).
pub fn write_files(files: &[(&Path, &[u8])]) -> Result<(), String> {
    outputs::write_files(files).map_err(|e| e.to_string())
}

/// Writes one line to stdout. If stdout is closed (a pipe into `head`), the process exits
/// quietly with success, as command-line tools do.
pub fn say(line: &str) {
    let mut out = std::io::stdout().lock();
    if writeln!(out, "{line}").and_then(|()| out.flush()).is_err() {
        std::process::exit(0);
    }
}

/// The run's inputs as `hybrid_ems` lists them, for its outputs to be added and checked.
pub fn paths_of(inputs: &[Vec<hybrid_ems::Input>]) -> outputs::RunPaths {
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
