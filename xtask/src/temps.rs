//! The CLI's signal handling: on Ctrl-C, SIGTERM or SIGHUP the daemons it started are
//! stopped and every temporary of this process removed (the registry is the `outputs`
//! crate's), so an interrupted run leaves the earlier outputs as they were.

use std::sync::Mutex;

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

/// On SIGINT, SIGTERM or SIGHUP: stop the children, remove every temporary, then exit 130.
/// Removing waits for a swap in progress to finish (`outputs::critical`).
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
        outputs::remove_all();
        eprintln!("interrupted: temporary files removed, earlier outputs left as they were");
        std::process::exit(130);
    });
}
