//! The layouts refactor changed no result: every summary id of `cargo xtask study` as it was
//! before (`tests/fixtures/summary_before_layouts.json`, written by the study at commit
//! 7daf074) is reproduced to a relative 1e-9, timings aside.

use std::process::Command;

/// Ids that moved for a stated reason, with the tolerance that reason allows.
///
/// The conventional CVT cars: the clutch now raises its slip speed above idle where the
/// engine cannot deliver at idle speed. The CVT's ratio fixed point starts from the ratio
/// for zero engine power, where a launch step slips; its first iterate is now a feasible
/// raised-speed launch instead of an infeasible one, and after the fixed point's six
/// iterations the converged ratio differs in the eighth digit (measured: at most 2.8e-8).
const MOVED: [(&str, f64); 6] = [
    ("G.1/jazz_cvt/city", 1e-7),
    ("G.1/jazz_cvt/highway", 1e-7),
    ("G.1/jazz_cvt/combined", 1e-7),
    ("G.1/ima_cvt/city", 1e-7),
    ("G.1/ima_cvt/highway", 1e-7),
    ("G.1/ima_cvt/combined", 1e-7),
];

fn by_id(text: &str) -> Vec<(String, Option<f64>)> {
    // The fixture is the old bare list of rows; summary.json is now `{settings, rows}`.
    let doc: serde_json::Value = serde_json::from_str(text).unwrap();
    let rows = doc.get("rows").unwrap_or(&doc).as_array().unwrap();
    rows.iter()
        .map(|r| (r["id"].as_str().unwrap().to_string(), r["ours"].as_f64()))
        .collect()
}

#[test]
fn every_study_result_is_as_before_the_layouts_refactor() {
    let fixture = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/summary_before_layouts.json"
    );
    let before = by_id(&std::fs::read_to_string(fixture).unwrap());
    let out = std::env::temp_dir().join(format!("study-unchanged-{}", std::process::id()));
    let res = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["study", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        res.status.success(),
        "{}",
        String::from_utf8_lossy(&res.stderr)
    );
    let after = by_id(&std::fs::read_to_string(out.join("summary.json")).unwrap());
    // Issue 24: no file of the full study holds NaN or inf (the commands' outputs are
    // scanned in finite_outputs.rs).
    let non_finite = test_support::finite::non_finite_in_files(&out);
    let _ = std::fs::remove_dir_all(&out);
    assert!(non_finite.is_empty(), "{}", non_finite.join("\n"));
    let mut checked = 0;
    for (id, old) in before.iter().filter(|(id, _)| !id.ends_with("_seconds")) {
        let new = after
            .iter()
            .find(|(i, _)| i == id)
            .unwrap_or_else(|| panic!("{id} is gone from the study"))
            .1;
        let (Some(old), Some(new)) = (old, new) else {
            assert_eq!(old.is_some(), new.is_some(), "{id}");
            continue;
        };
        let tol = MOVED.iter().find(|(m, _)| m == id).map_or(1e-9, |m| m.1);
        approx::assert_relative_eq!(new, *old, max_relative = tol, epsilon = 1e-12);
        checked += 1;
    }
    assert!(checked > 100, "{checked} ids compared");
}
