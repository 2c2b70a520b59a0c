//! No user input panics: every number and list of the hybrid presets set to hostile values
//! gives a structured error or a car that answers queries.

mod common;

use drivetrain::{Powertrain, Toggles, VehicleFile};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// JSON pointers of every number and array in `v`.
fn leaves(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                leaves(x, format!("{at}/{k}"), out);
            }
        }
        Value::Array(a) => {
            out.push(at.clone());
            if a.iter().all(Value::is_number) {
                // The ends are enough for a breakpoint list.
                for i in [0, a.len().saturating_sub(1)] {
                    out.push(format!("{at}/{i}"));
                }
            } else {
                for (i, x) in a.iter().enumerate() {
                    leaves(x, format!("{at}/{i}"), out);
                }
            }
        }
        Value::Number(_) => out.push(at),
        _ => {}
    }
}

fn exercise(text: &str) -> &'static str {
    let Ok(file) = VehicleFile::from_json("fuzz.json", text) else {
        return "rejected";
    };
    let Ok(car) = Powertrain::assemble(file) else {
        return "refused";
    };
    let cycle = cycles::by_name("ece").unwrap();
    let layout = car.layout(&Toggles::model("V").unwrap(), drivetrain::GearMode::Cycle);
    let Ok(cycle) = layout.prepare_cycle(&cycle) else {
        return "cycle";
    };
    let q = drivetrain::Query::at_soc(0.5);
    for k in [0, 15, 20, 30, 60, 100, 117] {
        let step = layout.step(&cycle, k);
        let _ = step.view();
        for p in [-3000.0, 0.0, 2000.0] {
            let _ = step.best(p, &q);
            let _ = step.at(p, true, 0.5);
        }
    }
    "assembled"
}

/// Every hostile edit of one preset under `prefix`, counted by how far it got.
fn sweep(name: &str, prefix: &str) -> BTreeMap<&'static str, usize> {
    let mut outcomes = BTreeMap::new();
    let base = common::json(name);
    let mut paths = Vec::new();
    leaves(&base, String::new(), &mut paths);
    for path in paths
        .iter()
        .filter(|p| p.starts_with(prefix) && !p.starts_with("/notes"))
    {
        let hostile = if base.pointer(path).is_some_and(Value::is_array) {
            vec![json!([]), json!([1.0])]
        } else {
            vec![json!(-1.0), json!(0.0), json!(1e300)]
        };
        for h in hostile {
            let mut v = base.clone();
            *v.pointer_mut(path).unwrap() = h.clone();
            let text = v.to_string();
            let r = catch_unwind(AssertUnwindSafe(|| exercise(&text)));
            let outcome = r.unwrap_or_else(|_| panic!("{name}{path} = {h} panicked"));
            *outcomes.entry(outcome).or_insert(0) += 1;
        }
    }
    outcomes
}

#[test]
fn hostile_values_never_panic() {
    let mut outcomes = BTreeMap::new();
    std::thread::scope(|s| {
        // The CVT hybrid shares every part but its layout and transmission with the MT one.
        let runs: Vec<_> = [("civic_ima_mt", ""), ("civic_ima_cvt", "/transmission")]
            .into_iter()
            .map(|(name, prefix)| s.spawn(move || sweep(name, prefix)))
            .collect();
        for run in runs {
            for (k, n) in run.join().expect("sweep thread") {
                *outcomes.entry(k).or_insert(0) += n;
            }
        }
    });
    // The sweep reaches every stage.
    assert!(
        outcomes.get("rejected").copied().unwrap_or(0) > 100,
        "{outcomes:?}"
    );
    assert!(
        outcomes.get("refused").copied().unwrap_or(0) > 0,
        "{outcomes:?}"
    );
    assert!(
        outcomes.get("assembled").copied().unwrap_or(0) > 10,
        "{outcomes:?}"
    );
}
