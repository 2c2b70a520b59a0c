//! The `--quick` study against a checked-in snapshot of its summary: a change that moves a
//! headline number shows up here, in review, not later. Also: two runs, the second with every
//! DP solved on the reference kernel, write byte-identical `summary.json` (timings go to
//! `timings.json`, which names the kernel).
//!
//! After an intended change: `UPDATE_SNAPSHOT=1 cargo test -p xtask --release --test snapshot`
//! rewrites `tests/fixtures/quick_summary.json` and prints every id that moved (old -> new),
//! went or came; commit it with the change that moved it, naming the moved ids in the
//! message (`.ci/snapshot-moves` checks that in CI).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The quick study into `out`, every DP solve on `kernel` (`dp::KERNEL_ENV`).
fn quick_study(out: &Path, kernel: &str) -> Vec<u8> {
    let res = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["study", "--quick", "--out", out.to_str().unwrap()])
        .env("HYBRID_EMS_DP_KERNEL", kernel)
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
    // The second run solves every DP on the reference kernel (issue 27): the convex one
    // must give the whole study's results bit for bit.
    let first = quick_study(&base.join("a"), "convex");
    let second = quick_study(&base.join("b"), "reference");
    assert!(
        first == second,
        "two --quick runs, on the convex and the reference DP kernel, wrote different summary.json"
    );
    let timings: serde_json::Value =
        serde_json::from_slice(&std::fs::read(base.join("a/timings.json")).unwrap()).unwrap();
    assert!(timings["total_seconds"].as_f64().is_some_and(|s| s > 0.0));
    assert_eq!(timings["dp_kernel"], "convex");
    let reference: serde_json::Value =
        serde_json::from_slice(&std::fs::read(base.join("b/timings.json")).unwrap()).unwrap();
    assert_eq!(reference["dp_kernel"], "reference");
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
    let want: Option<Vec<serde_json::Value>> = std::fs::read_to_string(fixture())
        .ok()
        .map(|t| serde_json::from_str(&t).expect("the snapshot is JSON"));
    let changes = compare(want.as_deref().unwrap_or(&[]), &rows);
    if std::env::var("UPDATE_SNAPSHOT").is_ok_and(|v| v == "1") {
        let text = serde_json::to_string_pretty(&rows).unwrap() + "\n";
        std::fs::write(fixture(), text).unwrap();
        // What the commit that carries the new snapshot must name (.ci/snapshot-moves); to
        // the stderr handle, which the harness does not capture, so it shows without
        // --nocapture.
        let _ = writeln!(
            std::io::stderr(),
            "wrote {}\n{}",
            fixture().display(),
            changes.report()
        );
        return;
    }
    assert!(want.is_some(), "no snapshot at {}", fixture().display());
    assert!(
        changes.is_empty(),
        "the quick study's numbers changed (UPDATE_SNAPSHOT=1 to accept, and name the moved ids in the commit message):\n{}",
        changes.report()
    );
    let ids = |v: &[serde_json::Value]| -> Vec<String> {
        v.iter()
            .map(|r| r["id"].as_str().unwrap().to_owned())
            .collect()
    };
    assert_eq!(
        ids(&rows),
        ids(want.as_deref().unwrap_or(&[])),
        "the same ids, in another order"
    );
}

/// What moved between the snapshot and a run: existing ids whose value, thesis figure, unit
/// or quantity changed (each with old -> new), ids gone, ids new.
#[derive(Debug, Default)]
struct Changes {
    moved: Vec<String>,
    removed: Vec<String>,
    added: Vec<String>,
}

impl Changes {
    fn is_empty(&self) -> bool {
        self.moved.is_empty() && self.removed.is_empty() && self.added.is_empty()
    }

    fn report(&self) -> String {
        if self.is_empty() {
            return "no id moved, none added or removed".to_string();
        }
        let mut out = Vec::new();
        for (what, list) in [
            ("moved", &self.moved),
            ("removed", &self.removed),
            ("added", &self.added),
        ] {
            if !list.is_empty() {
                out.push(format!("{} {what}:\n  {}", list.len(), list.join("\n  ")));
            }
        }
        out.join("\n")
    }
}

/// Compares rows by id, at the tolerance `.ci/snapshot-moves` uses (relative 1e-9).
fn compare(want: &[serde_json::Value], got: &[serde_json::Value]) -> Changes {
    let id = |r: &serde_json::Value| r["id"].as_str().unwrap_or_default().to_owned();
    let find = |rows: &[serde_json::Value], i: &str| rows.iter().find(|r| id(r) == i).cloned();
    let mut c = Changes::default();
    for w in want {
        let i = id(w);
        let Some(g) = find(got, &i) else {
            c.removed.push(i);
            continue;
        };
        let (a, b) = (w["ours"].as_f64(), g["ours"].as_f64());
        let value_moved = match (a, b) {
            (Some(a), Some(b)) => !approx::relative_eq!(a, b, max_relative = 1e-9, epsilon = 1e-12),
            (a, b) => a.is_some() != b.is_some(),
        };
        if value_moved {
            let rel = match (a, b) {
                (Some(a), Some(b)) if a != 0.0 => format!(" ({:+.3e} relative)", b / a - 1.0),
                _ => String::new(),
            };
            c.moved
                .push(format!("{i}: {} -> {}{rel}", w["ours"], g["ours"]));
        }
        for key in ["thesis", "unit", "quantity"] {
            if w[key] != g[key] {
                c.moved.push(format!("{i}: {key} {} -> {}", w[key], g[key]));
            }
        }
    }
    for g in got {
        if find(want, &id(g)).is_none() {
            c.added.push(format!("{}: {}", id(g), g["ours"]));
        }
    }
    c
}

#[test]
fn a_moved_value_a_changed_unit_and_a_new_id_are_each_reported() {
    let row = |id: &str, ours: f64, unit: &str| serde_json::json!({"id": id, "quantity": "fuel", "unit": unit, "ours": ours, "thesis": null});
    let want = [row("a", 1.0, "g"), row("b", 2.0, "g"), row("c", 3.0, "g")];
    let got = [
        row("a", 1.0 + 1e-12, "g"),
        row("b", 2.5, "g"),
        row("c", 3.0, "kg"),
        row("d", 4.0, "g"),
    ];
    let c = compare(&want, &got);
    assert_eq!(
        c.moved,
        [
            "b: 2.0 -> 2.5 (+2.500e-1 relative)",
            "c: unit \"g\" -> \"kg\""
        ]
    );
    assert!(c.removed.is_empty());
    assert_eq!(c.added, ["d: 4.0"]);
    let gone = compare(&got, &want);
    assert_eq!(gone.removed, ["d"]);
    assert!(compare(&want, &want).is_empty());
}
