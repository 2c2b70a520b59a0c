//! The registry: the exact list of linked kinds, and every kind's JSON round trip by its tag.

mod common;

use components::{kinds, Battery, Clutch, Engine, Motor, Transmission};
use serde::{de::DeserializeOwned, Serialize};
use serde_json::Value;
use std::collections::BTreeSet;

#[test]
fn exactly_the_component_kinds_are_registered() {
    let mut tags: Vec<&str> = kinds().iter().map(|k| k.tag).collect();
    tags.sort_unstable();
    assert_eq!(
        tags,
        [
            "cvt",
            "friction_clutch",
            "internal_resistance_battery",
            "loss_model_motor",
            "manual_transmission",
            "tabulated_engine",
            "tabulated_motor",
            "willans_engine",
        ]
    );
    let pairs: Vec<(&str, &str)> = kinds().iter().map(|k| (k.role, k.tag)).collect();
    assert_eq!(
        pairs,
        [
            ("battery", "internal_resistance_battery"),
            ("clutch", "friction_clutch"),
            ("engine", "tabulated_engine"),
            ("engine", "willans_engine"),
            ("motor", "loss_model_motor"),
            ("motor", "tabulated_motor"),
            ("transmission", "cvt"),
            ("transmission", "manual_transmission"),
        ],
        "kinds() is sorted by role, then tag"
    );
    assert!(kinds().iter().all(|k| !k.summary.trim().is_empty()));
}

/// Numbers compare as f64 (`0` and `0.0` are one value); every key of `given` must survive.
fn assert_contains(given: &Value, got: &Value, at: &str) {
    match (given, got) {
        (Value::Number(a), Value::Number(b)) => {
            assert_eq!(a.as_f64(), b.as_f64(), "{at}");
        }
        (Value::Array(a), Value::Array(b)) => {
            assert_eq!(a.len(), b.len(), "{at}");
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                assert_contains(x, y, &format!("{at}[{i}]"));
            }
        }
        (Value::Object(a), Value::Object(b)) => {
            for (k, x) in a {
                let y = b.get(k).unwrap_or_else(|| panic!("{at}.{k} lost"));
                assert_contains(x, y, &format!("{at}.{k}"));
            }
        }
        _ => assert_eq!(given, got, "{at}"),
    }
}

/// JSON → `Box<dyn Trait>` → JSON with `"type": tag` → back → the same JSON again.
fn round_trip<T: ?Sized>(example: &Value, tag: &str)
where
    Box<T>: Serialize + DeserializeOwned,
{
    let boxed: Box<T> = serde_json::from_value(example.clone())
        .unwrap_or_else(|e| panic!("{tag}: example does not parse: {e}"));
    let first = serde_json::to_value(&boxed).expect("serializes");
    assert_eq!(first["type"], Value::from(tag));
    assert_contains(example, &first, tag);
    let again: Box<T> = serde_json::from_value(first.clone()).expect("own output parses");
    let second = serde_json::to_value(&again).expect("serializes");
    assert_eq!(first, second, "{tag}: second round trip differs");
}

fn round_trip_by_role(role: &str, example: &Value) {
    let tag = example["type"].as_str().expect("example has a type");
    match role {
        "engine" => round_trip::<dyn Engine>(example, tag),
        "motor" => round_trip::<dyn Motor>(example, tag),
        "battery" => round_trip::<dyn Battery>(example, tag),
        "transmission" => round_trip::<dyn Transmission>(example, tag),
        "clutch" => round_trip::<dyn Clutch>(example, tag),
        other => panic!("no round trip for role {other}"),
    }
}

#[test]
fn every_kind_round_trips_through_its_trait_object() {
    let mut examples: Vec<(String, Value)> = Vec::new();
    for name in common::preset_names() {
        let v = common::preset(&name);
        for role in ["engine", "motor", "battery", "transmission", "clutch"] {
            if v[role].is_object() {
                examples.push((role.to_string(), v[role].clone()));
            }
        }
    }
    examples.push(("engine".into(), common::small_engine()));
    examples.push(("motor".into(), common::small_motor()));
    let mut covered = BTreeSet::new();
    for (role, example) in &examples {
        round_trip_by_role(role, example);
        covered.insert((
            role.clone(),
            example["type"].as_str().unwrap_or("").to_string(),
        ));
    }
    let registered: BTreeSet<(String, String)> = kinds()
        .iter()
        .map(|k| (k.role.to_string(), k.tag.to_string()))
        .collect();
    assert_eq!(
        covered, registered,
        "every registered kind needs an example"
    );
}

#[test]
fn a_tag_of_another_role_is_rejected() {
    let clutch = common::preset("civic_ima_mt")["clutch"].clone();
    let err = serde_json::from_value::<Box<dyn Engine>>(clutch).unwrap_err();
    assert!(err.to_string().contains("friction_clutch"), "{err}");
}
