//! Issue 11's fuzz targets in the test suite: a few thousand mutated files per run through
//! every loader (vehicle, component, cycle CSV and JSON, controller), under a 2 GiB
//! address-space limit; `cargo xtask fuzz` runs 10^5 nightly-style.

use std::process::Command;

#[test]
fn mutated_files_never_panic_hang_or_give_non_finite_results() {
    let out = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 2097152 && exec \"$0\" fuzz --cases 3000 --seed 7")
        .arg(env!("CARGO_BIN_EXE_xtask"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    for target in [
        "vehicle",
        "component",
        "cycle-csv",
        "cycle-json",
        "controller",
    ] {
        let line = err
            .lines()
            .find(|l| l.starts_with(&format!("fuzz: {target} ")))
            .unwrap_or_else(|| panic!("no line for {target}: {err}"));
        // Both outcomes must occur, or the mutations test nothing past the parser.
        let accepted: u32 = line
            .split(": ")
            .nth(2)
            .and_then(|s| s.split(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap();
        assert!((20..=500).contains(&accepted), "{line}");
    }
}
