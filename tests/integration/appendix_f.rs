//! Appendix F's Table 3 (`studies/appendix_f/`): every research step's vehicle differs from
//! the one it is compared with in exactly the parts the step swaps, assembled from the same
//! part files, and every vehicle of the folder is a step's.

use drivetrain::VehicleFile;
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

fn folder() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../studies/appendix_f")
}

fn steps() -> Vec<Value> {
    let text = std::fs::read_to_string(folder().join("steps.json")).expect("steps.json");
    let v: Value = serde_json::from_str(&text).expect("JSON");
    v["steps"].as_array().expect("steps").clone()
}

/// The slots a part letter of Table 3 fills.
fn slots_of(letter: char) -> &'static [&'static str] {
    match letter {
        'T' => &[
            "architecture",
            "transmission",
            "clutch",
            "motor",
            "generator",
        ],
        'P' => &["engine"],
        'V' => &["body"],
        'S' => &["battery", "motor"],
        other => panic!("unknown part letter {other}"),
    }
}

/// Each slot of a vehicle file: as written (`raw`) and as assembled (parts resolved).
fn slots(name: &str) -> (BTreeMap<String, Value>, BTreeMap<String, Value>) {
    let path = folder().join(format!("{name}.json"));
    let raw: Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("vehicle")).expect("JSON");
    let file = VehicleFile::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let mut done = serde_json::to_value(&file).expect("serialises");
    let keep = |v: &mut Value| {
        let o = v.as_object_mut().expect("object");
        for k in ["name", "notes", "parts"] {
            o.remove(k);
        }
        o.iter()
            .filter(|(_, x)| !x.is_null())
            .map(|(k, x)| (k.clone(), x.clone()))
            .collect::<BTreeMap<_, _>>()
    };
    let mut raw = raw;
    (keep(&mut raw), keep(&mut done))
}

/// The slots in which two slot maps differ (present in one only, or different).
fn differing(a: &BTreeMap<String, Value>, b: &BTreeMap<String, Value>) -> BTreeSet<String> {
    a.keys()
        .chain(b.keys())
        .filter(|k| a.get(*k) != b.get(*k))
        .cloned()
        .collect()
}

#[test]
fn each_step_swaps_exactly_its_parts_and_shares_the_others_files() {
    for st in steps() {
        let (id, swap) = (st["id"].as_str().unwrap(), st["swap"].as_str().unwrap());
        let (a, b) = (
            st["vehicle"].as_str().unwrap(),
            st["against"].as_str().unwrap(),
        );
        let allowed: BTreeSet<&str> = swap
            .chars()
            .flat_map(|c| slots_of(c).iter().copied())
            .collect();
        let ((raw_a, done_a), (raw_b, done_b)) = (slots(a), slots(b));
        for (what, diff) in [
            ("as written", differing(&raw_a, &raw_b)),
            ("assembled", differing(&done_a, &done_b)),
        ] {
            assert!(
                !diff.is_empty(),
                "step {id}: {a} and {b} are the same car ({what})"
            );
            for slot in &diff {
                assert!(
                    allowed.contains(slot.as_str()),
                    "step {id} swaps {swap}, but {a} and {b} also differ in `{slot}` ({what})"
                );
            }
            // Every swapped letter changes something.
            for c in swap.chars() {
                assert!(
                    slots_of(c).iter().any(|s| diff.contains(*s)),
                    "step {id}: {c} is said to be swapped but its slots are equal ({what})"
                );
            }
        }
    }
}

#[test]
fn every_vehicle_of_the_folder_is_a_step_of_the_table() {
    let used: BTreeSet<String> = steps()
        .iter()
        .flat_map(|s| {
            [
                s["vehicle"].as_str().unwrap(),
                s["against"].as_str().unwrap(),
            ]
        })
        .map(str::to_string)
        .collect();
    let files: BTreeSet<String> = std::fs::read_dir(folder())
        .expect("folder")
        .filter_map(|e| {
            let p = e.expect("entry").path();
            let stem = p.file_stem()?.to_str()?.to_string();
            (p.extension()? == "json" && stem != "steps").then_some(stem)
        })
        .collect();
    assert_eq!(files, used);
}
