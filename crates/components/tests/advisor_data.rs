//! The shipped ADVISOR copies (`data/advisor/`) are ADVISOR's numbers, unchanged: each equals
//! the conversion of `../shared/data/advisor/` (skipped, visibly, where that folder is absent).

mod common;

use common::advisor;
use serde_json::Value;

/// The shipped copy without its line of origin.
fn without_source(mut v: Value) -> Value {
    let origin = v
        .as_object_mut()
        .and_then(|o| o.remove("source"))
        .expect("each shipped file names its origin");
    let origin = origin.as_str().unwrap_or_default();
    assert!(
        origin.contains("ADVISOR") && origin.contains("LICENSE-ADVISOR.txt"),
        "{origin}"
    );
    v
}

/// Equal structure and equal numbers (`42600` and `42600.0` are the same value), at `path`.
fn assert_same(a: &Value, b: &Value, path: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            assert_eq!(x.as_f64(), y.as_f64(), "{path}");
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                assert_same(p, q, &format!("{path}[{i}]"));
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            let keys = |o: &serde_json::Map<String, Value>| o.keys().cloned().collect::<Vec<_>>();
            assert_eq!(keys(x), keys(y), "{path}");
            for (k, v) in x {
                assert_same(v, &y[k], &format!("{path}.{k}"));
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

#[test]
fn shipped_insight_engine_is_fc_insight_converted() {
    let Some(fc) = advisor::shared("FC_INSIGHT") else {
        return;
    };
    let ours = without_source(advisor::shipped("FC_INSIGHT"));
    assert_same(&ours, &advisor::engine(&fc, false), "FC_INSIGHT");
}

#[test]
fn shipped_insight_motor_is_mc_insight_draft_converted() {
    let Some(mc) = advisor::shared("MC_INSIGHT_draft") else {
        return;
    };
    let ours = without_source(advisor::shipped("MC_INSIGHT_draft"));
    assert_same(&ours, &advisor::motor(&mc, 144.0), "MC_INSIGHT_draft");
}

#[test]
fn the_licence_sits_beside_the_copies() {
    let licence = test_support::project_file("data/advisor/LICENSE-ADVISOR.txt");
    let text = std::fs::read_to_string(&licence).unwrap_or_else(|e| panic!("{licence:?}: {e}"));
    assert!(text.contains("Alliance for Sustainable Energy"));
    assert!(text.contains("Permission is hereby granted"));
}
