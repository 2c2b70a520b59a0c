//! Which process a temporary belongs to, and whether it still runs: a process is its PID and
//! its start time (`/proc/PID/stat`), so a PID reused by another process is not mistaken for
//! the owner. Where `/proc` is missing every owner counts as alive and nothing is cleaned.

use std::path::Path;
use std::sync::OnceLock;

/// A process: its PID and, where `/proc` tells it, its start time in clock ticks after boot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Process {
    /// The process id.
    pub pid: u32,
    /// Its start time; `None` in names written before start times were recorded, or where
    /// `/proc` is missing.
    pub start: Option<u64>,
}

/// What `/proc/PID/stat` says: start time and whether it is a zombie (ended, not yet reaped).
fn stat(pid: u32) -> Option<(u64, bool)> {
    let text = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name (field 2) is in parentheses and may hold spaces and `)`.
    let rest = &text[text.rfind(')')? + 1..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // Field 3 is the state, field 22 the start time: indexes 0 and 19 after the name.
    let zombie = matches!(fields.first(), Some(&"Z") | Some(&"X"));
    Some((fields.get(19)?.parse().ok()?, zombie))
}

/// This process.
pub fn this() -> Process {
    static THIS: OnceLock<Process> = OnceLock::new();
    *THIS.get_or_init(|| {
        let pid = std::process::id();
        Process {
            pid,
            start: stat(pid).map(|(s, _)| s),
        }
    })
}

/// Whether `p` still runs. A name without a start time is alive while its PID is; where the
/// start time cannot be read, it is alive (nothing of a live run is ever touched).
pub fn alive(p: Process) -> bool {
    let me = this();
    if p.pid == me.pid && (p.start.is_none() || p.start == me.start) {
        return true;
    }
    if !Path::new("/proc/self").exists() {
        return true;
    }
    if !Path::new("/proc").join(p.pid.to_string()).exists() {
        return false;
    }
    match (stat(p.pid), p.start) {
        (Some((_, true)), _) => false,
        (Some((start, false)), Some(want)) => start == want,
        _ => true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn this_process_is_alive_and_a_reused_pid_is_not_the_owner() {
        let me = this();
        assert!(alive(me));
        assert!(alive(Process {
            pid: me.pid,
            start: None
        }));
        if let Some(s) = me.start {
            assert!(!alive(Process {
                pid: me.pid,
                start: Some(s + 1)
            }));
        }
        assert!(!alive(Process {
            pid: 4_194_303,
            start: None
        }));
    }
}
