//! The `--quick` study against a checked-in snapshot of its summary: a change that moves a
//! headline number shows up here, in review, not later. Also: two runs write byte-identical
//! `summary.json` (timings go to `timings.json`).
//!
//! After an intended change: `UPDATE_SNAPSHOT=1 cargo test -p xtask --release --test snapshot`
//! rewrites `tests/fixtures/quick_summary.json`; commit it with the change that moved it.

use std::path::{Path, PathBuf};
use std::process::Command;

fn quick_study(out: &Path) -> Vec<u8> {
    let res = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["study", "--quick", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        res.status.success(),
        "{}",
        String::from_utf8_lossy(&res.stderr)
    );
    std::fs::read(out.join("summary.json")).unwrap()
}

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/quick_summary.json")
}

#[test]
fn quick_study_matches_its_snapshot_and_repeats_byte_for_byte() {
    let base = std::env::temp_dir().join(format!("study-snapshot-{}", std::process::id()));
    let first = quick_study(&base.join("a"));
    let second = quick_study(&base.join("b"));
    assert!(
        first == second,
        "two --quick runs wrote different summary.json"
    );
    let timings: serde_json::Value =
        serde_json::from_slice(&std::fs::read(base.join("a/timings.json")).unwrap()).unwrap();
    assert!(timings["total_seconds"].as_f64().is_some_and(|s| s > 0.0));
    // The maps read as maps: rpm, labelled iso-lines, a colour bar with its unit.
    let svg = |f: &str| {
        let text = std::fs::read_to_string(base.join("a/figures").join(f)).unwrap();
        text.replace('\n', "")
    };
    let engine = svg("engine_map_V.svg");
    for must in ["engine speed [rpm]", "BSFC [g/kWh]", ">260<", ">300<"] {
        assert!(engine.contains(must), "engine_map_V.svg lacks {must}");
    }
    let motor = svg("motor_map_V.svg");
    for must in ["motor speed [rpm]", "efficiency [-]", ">0.90<"] {
        assert!(motor.contains(must), "motor_map_V.svg lacks {must}");
    }
    // Issue 24: no file of either quick study holds NaN or inf.
    let non_finite = test_support::finite::non_finite_in_files(&base);
    let _ = std::fs::remove_dir_all(&base);
    assert!(non_finite.is_empty(), "{}", non_finite.join("\n"));

    let doc: serde_json::Value = serde_json::from_slice(&first).unwrap();
    let rows = doc["rows"].as_array().expect("rows").clone();
    assert!(
        rows.iter().all(|r| r["unit"] != "s (wall clock)"),
        "timings stay out of summary.json"
    );
    if std::env::var("UPDATE_SNAPSHOT").is_ok_and(|v| v == "1") {
        let text = serde_json::to_string_pretty(&rows).unwrap() + "\n";
        std::fs::write(fixture(), text).unwrap();
        eprintln!("wrote {}", fixture().display());
        return;
    }
    let want: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(fixture()).unwrap()).unwrap();
    let ids = |v: &[serde_json::Value]| -> Vec<String> {
        v.iter()
            .map(|r| r["id"].as_str().unwrap().to_owned())
            .collect()
    };
    assert_eq!(ids(&rows), ids(&want), "the ids of the quick study changed");
    let mut moved = Vec::new();
    for (got, want) in rows.iter().zip(&want) {
        let (g, w) = (
            got["ours"].as_f64().unwrap(),
            want["ours"].as_f64().unwrap(),
        );
        if !approx::relative_eq!(g, w, max_relative = 1e-9, epsilon = 1e-12) {
            moved.push(format!("{}: {w} -> {g}", got["id"]));
        }
        assert_eq!(got["thesis"], want["thesis"], "{}", got["id"]);
        assert_eq!(got["unit"], want["unit"], "{}", got["id"]);
    }
    assert!(
        moved.is_empty(),
        "{} headline numbers moved (UPDATE_SNAPSHOT=1 to accept):\n  {}",
        moved.len(),
        moved.join("\n  ")
    );
}
