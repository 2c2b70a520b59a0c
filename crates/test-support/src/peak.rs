//! The peak memory of one piece of work, measured in a process of its own: a test of the
//! current test binary runs again as a child with a case named in its environment, does
//! the work, and prints its own peak resident memory (Linux `VmHWM`) for the parent.
//!
//! ```no_run
//! #[test]
//! fn child() {
//!     let Some(case) = test_support::peak::child_case() else { return };
//!     // ... the work of `case` ...
//!     test_support::peak::report();
//! }
//!
//! #[test]
//! fn estimate_bounds_the_peak() {
//!     let Some(p) = test_support::peak::of("child", "nedc_100j") else { return };
//!     assert!(p.peak < 200e6);
//! }
//! ```

use std::process::Command;

/// The variable that names the case a child runs.
const CASE_VAR: &str = "HYBRID_EMS_PEAK_CASE";
/// The line a child prints its peak on, and what it held when the peak was reset.
const TAG: &str = "HYBRID_EMS_PEAK_BYTES";
const BASE_TAG: &str = "HYBRID_EMS_PEAK_BASE";

/// What a child measured (bytes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Peak resident memory of the whole process.
    pub peak: f64,
    /// What it held when its peak was last [`reset`] (0 without one): `peak - base` is what
    /// the work after it added.
    pub base: f64,
}

static BASE: std::sync::Mutex<f64> = std::sync::Mutex::new(0.0);

fn status(field: &str) -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(field))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// Peak resident memory of this process so far (bytes), where the kernel reports it.
pub fn peak_rss_bytes() -> Option<f64> {
    status("VmHWM:")
}

/// Starts the peak afresh from what the process holds now (Linux `clear_refs`), so that
/// what a child made ready before the work (a trace read in) does not count; `false` where
/// the kernel does not allow it.
pub fn reset() -> bool {
    let ok = std::fs::write("/proc/self/clear_refs", "5").is_ok();
    if let (true, Some(now), Ok(mut base)) = (ok, status("VmRSS:"), BASE.lock()) {
        *base = now;
    }
    ok
}

/// The case this process was started to measure (`None`: not a child).
pub fn child_case() -> Option<String> {
    std::env::var(CASE_VAR).ok()
}

/// In a child: prints its peak for the parent.
pub fn report() {
    if let Some(b) = peak_rss_bytes() {
        println!("{TAG} {b}");
    }
    if let Ok(base) = BASE.lock() {
        println!("{BASE_TAG} {base}");
    }
}

/// What test `test` of this binary measured run alone for `case`, or `None` with a visible
/// skip where the kernel reports no peak.
pub fn of(test: &str, case: &str) -> Option<Peak> {
    if peak_rss_bytes().is_none() {
        eprintln!("SKIP: no /proc/self/status VmHWM here: the peak of {case} cannot be measured");
        return None;
    }
    let exe = std::env::current_exe().expect("the test binary's path");
    let out = Command::new(exe)
        .args([test, "--exact", "--nocapture", "--test-threads=1"])
        .env(CASE_VAR, case)
        .output()
        .expect("the test binary runs again");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{case}: the child failed:\n{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let value = |tag: &str| -> f64 {
        let v = text
            .lines()
            .find_map(|l| l.split_once(tag).map(|(_, b)| b))
            .unwrap_or_else(|| panic!("{case}: the child printed no {tag}:\n{text}"));
        v.trim().parse().expect("a number of bytes")
    };
    Some(Peak {
        peak: value(TAG),
        base: value(BASE_TAG),
    })
}
