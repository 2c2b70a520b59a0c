//! This process's temporary files and directories: removed on error, on Ctrl-C or SIGTERM,
//! and recognised (our name pattern, a dead owner) and cleaned when a killed run left them.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Every temporary path this process has made and not yet renamed into place.
static TEMPS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Daemons this process started (`slurm-selftest`), stopped by PID on a signal.
static CHILDREN: Mutex<Vec<u32>> = Mutex::new(Vec::new());

/// Registers a child process to stop (SIGTERM, by its PID) if this process is interrupted.
pub fn register_child(pid: u32) {
    CHILDREN
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .push(pid);
}

/// Forgets a child that has been stopped.
pub fn forget_child(pid: u32) {
    CHILDREN
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .retain(|p| *p != pid);
}

/// The tag in every temporary name: `.NAME.tmp-hybrid-ems-PID` (and `.old-hybrid-ems-PID`
/// for an old output moved aside during a swap).
pub const TAG: &str = "-hybrid-ems-";

fn lock() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    TEMPS
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

fn remove(path: &Path) {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_dir() => {
            let _ = std::fs::remove_dir_all(path);
        }
        Ok(_) => {
            let _ = std::fs::remove_file(path);
        }
        Err(_) => {}
    }
}

/// On SIGINT, SIGTERM or SIGHUP: remove every registered temporary, then exit 130. The
/// handler takes the registry's lock, so a swap in progress ([`critical`]) finishes first.
pub fn install_signal_handler() {
    let _ = ctrlc::set_handler(|| {
        let children: Vec<u32> = CHILDREN
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .drain(..)
            .collect();
        for pid in children.iter().rev() {
            let _ = std::process::Command::new("kill")
                .args(["-TERM", &pid.to_string()])
                .stderr(std::process::Stdio::null())
                .status();
        }
        let mut temps = lock();
        for p in temps.drain(..) {
            remove(&p);
        }
        eprintln!("interrupted: temporary files removed, earlier outputs left as they were");
        std::process::exit(130);
    });
}

/// A temporary path, removed when dropped unless [`Temp::keep`] was called (after it was
/// renamed into place).
#[derive(Debug)]
pub struct Temp {
    path: PathBuf,
}

impl Temp {
    /// Registers `path` (not yet created) as this process's temporary.
    pub fn new(path: PathBuf) -> Self {
        lock().push(path.clone());
        Self { path }
    }

    /// Takes over `path`, already in the registry, to remove it when dropped.
    pub fn adopt(path: PathBuf) -> Self {
        Self { path }
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        let mut temps = lock();
        if let Some(i) = temps.iter().position(|p| *p == self.path) {
            temps.swap_remove(i);
            remove(&self.path);
        }
    }
}

/// Runs `f` with the signal handler held off, so renames that belong together are not cut
/// in half; `f` gets the registry, to drop from it the temporaries it moved into place.
pub fn critical<T>(f: impl FnOnce(&mut Vec<PathBuf>) -> T) -> T {
    let mut temps = lock();
    f(&mut temps)
}

/// The temporary name for `name` in its directory: `.NAME.KIND-hybrid-ems-PID`.
pub fn name_for(name: &str, kind: &str) -> String {
    format!(".{name}.{kind}{TAG}{}", std::process::id())
}

/// The owner's process id if `entry` is a temporary of `name` of one of `kinds`.
pub fn owner(entry: &str, name: &str, kinds: &[&str]) -> Option<(String, u32)> {
    let rest = entry.strip_prefix(&format!(".{name}."))?;
    kinds.iter().find_map(|k| {
        let pid = rest.strip_prefix(&format!("{k}{TAG}"))?;
        pid.parse().ok().map(|p| ((*k).to_string(), p))
    })
}

/// Whether process `pid` still runs (where `/proc` says so; elsewhere assume it does, so
/// nothing of a live run is ever touched).
pub fn alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    let proc_dir = Path::new("/proc");
    !proc_dir.join("self").exists() || proc_dir.join(pid.to_string()).exists()
}

/// Removes the temporary files of `name` in `dir` that killed runs of this program left.
pub fn remove_stale_files(dir: &Path, name: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let entry = e.file_name().to_string_lossy().into_owned();
        if let Some((_, pid)) = owner(&entry, name, &["tmp"]) {
            let is_file = e.file_type().is_ok_and(|t| t.is_file());
            if is_file && !alive(pid) {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}
