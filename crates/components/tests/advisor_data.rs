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
/// Values the conversion computes (`derived`, a JSON path part such as `resistance`) may
/// differ in the last bit: the copy was computed from the original's decimal text, and
/// serde_json's float parsing is not always correctly rounded.
fn assert_same(a: &Value, b: &Value, path: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) if path.contains("resistance") => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            approx::assert_relative_eq!(x, y, max_relative = 1e-14);
        }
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

/// Each shipped copy against the conversion of its original, and loadable as its kind.
fn check(name: &str, convert: impl Fn(&Value) -> Value) {
    let Some(original) = advisor::shared(name) else {
        return;
    };
    let shipped = advisor::shipped(name);
    let ours = without_source(shipped.clone());
    assert_same(&ours, &convert(&original), name);
}

/// Every shipped copy parses as its kind and validates on its own (no `../shared` needed).
#[test]
fn every_shipped_copy_loads_and_validates() {
    use components::{Battery, Engine, Motor};
    let dir = test_support::project_file("data/advisor");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("data/advisor") {
        let path = entry.expect("entry").path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("readable");
        let v: Value = serde_json::from_str(&text).expect("JSON");
        let checked = match v["type"].as_str() {
            Some("tabulated_engine") => {
                serde_json::from_value::<Box<dyn Engine>>(v).map(|e| e.validate())
            }
            Some("tabulated_motor") => {
                serde_json::from_value::<Box<dyn Motor>>(v).map(|m| m.validate())
            }
            Some("internal_resistance_battery") => {
                serde_json::from_value::<Box<dyn Battery>>(v).map(|b| b.validate())
            }
            Some("tabulated_cvt") => {
                serde_json::from_value::<Box<dyn components::Transmission>>(v).map(|t| t.validate())
            }
            other => panic!("{path:?}: unexpected kind {other:?}"),
        };
        checked
            .unwrap_or_else(|e| panic!("{path:?}: {e}"))
            .unwrap_or_else(|e| panic!("{path:?}: {e}"));
        n += 1;
    }
    assert_eq!(n, 15, "the shipped library");
}

#[test]
fn shipped_engines_are_the_advisor_files_converted() {
    for name in [
        "FC_INSIGHT",
        "FC_PRIUS_JPN",
        "FC_CI37",
        "FC_CI67",
        "FC_SI41_emis",
        "FC_SI63_emis",
        "FC_SI95",
    ] {
        check(name, advisor::engine);
    }
}

#[test]
fn diesel_copies_carry_the_files_diesel_fuel() {
    for (name, density, lhv) in [
        ("FC_CI37", 0.85, 43_000.0),
        ("FC_CI67", 0.835, 42_425.813_750_677_63),
    ] {
        let e = advisor::shipped(name);
        assert_eq!(e["fuel_density_kg_l"].as_f64(), Some(density), "{name}");
        assert_eq!(e["lhv_j_g"].as_f64(), Some(lhv), "{name}");
    }
}

#[test]
fn shipped_motors_are_the_advisor_files_converted() {
    check("MC_INSIGHT_draft", |mc| advisor::motor(mc, 144.0));
    check("MC_PRIUS_JPN", |mc| advisor::motor(mc, 288.0));
    check("MC_PM49", |mc| advisor::motor(mc, 288.0));
}

#[test]
fn shipped_generator_is_the_speed_positive_half_of_gc_prius_jpn() {
    check("GC_PRIUS_JPN", |gc| {
        // The half left out mirrors the half kept, so nothing is lost.
        let w = advisor::values(gc, "speed_breakpoints");
        let eff = advisor::rows(gc, "efficiency_map");
        for i in 0..w.len() {
            let j = w.len() - 1 - i;
            assert_eq!(w[i], -w[j]);
            assert_eq!(eff[i], eff[j]);
        }
        advisor::generator(gc, 288.0)
    });
    let source = advisor::shipped("GC_PRIUS_JPN")["source"]
        .as_str()
        .unwrap_or_default()
        .to_owned();
    for says in ["a guess", "speed >= 0 half", "efficiency map", "lossless"] {
        assert!(source.contains(says), "{says}: {source}");
    }
}

#[test]
fn shipped_batteries_are_one_module_of_the_advisor_files() {
    // ESS_NIMH6's resistances are copied, so the tolerance above never comes into play:
    // they must be the same bits.
    let Some(es) = advisor::shared("ESS_NIMH6") else {
        return;
    };
    let ours = advisor::shipped("ESS_NIMH6");
    assert_eq!(
        ours["discharge_resistance_ohm"],
        advisor::nimh6_module(&es)["discharge_resistance_ohm"]
    );
    check("ESS_NIMH6", advisor::nimh6_module);
    check("ESS_NiMH7_rc_temp", advisor::nimh7_rc_module);
}

#[test]
fn prius_engine_source_names_the_wot_artefact() {
    let source = advisor::shipped("FC_PRIUS_JPN")["source"]
        .as_str()
        .unwrap_or_default()
        .to_owned();
    assert!(
        source.contains("repeat the full-throttle fuel rate"),
        "{source}"
    );
}

/// The gearbox ratios of a shipped CVT copy are ADVISOR's overall ratios over the final drive
/// (to rounding: 8.745 / 5.83 is 1.5000000000000002 in binary); the rest is equal.
fn check_cvt(name: &str) {
    let Some(tx) = advisor::shared(name) else {
        return;
    };
    let ours = without_source(advisor::shipped(name));
    let fd = ours["final_drive_ratio"].as_f64().expect("final drive");
    let mut theirs = advisor::cvt(&tx, fd);
    for key in ["ratio_breakpoints", "ratio_min", "ratio_max"] {
        let (a, b) = (&ours[key], &theirs[key]);
        let pairs: Vec<(f64, f64)> = match (a.as_array(), b.as_array()) {
            (Some(x), Some(y)) => x
                .iter()
                .zip(y)
                .map(|(p, q)| (p.as_f64().unwrap(), q.as_f64().unwrap()))
                .collect(),
            _ => vec![(a.as_f64().unwrap(), b.as_f64().unwrap())],
        };
        for (p, q) in pairs {
            approx::assert_relative_eq!(p, q, max_relative = 1e-12);
        }
        theirs[key] = a.clone();
    }
    assert_same(&ours, &theirs, name);
    let t: Box<dyn components::Transmission> = serde_json::from_value(ours).unwrap();
    t.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
}

#[test]
fn shipped_subaru_cvt_is_tx_cvt50_subaru_without_its_final_drive() {
    check_cvt("TX_CVT50_SUBARU");
    let ours = advisor::shipped("TX_CVT50_SUBARU");
    assert_eq!(ours["final_drive_ratio"], 5.83);
    assert!(ours["source"]
        .as_str()
        .unwrap()
        .contains("5.83 final drive"));
}

#[test]
fn shipped_folsom_cvt_is_tx_cvt50_folsom_converted() {
    check_cvt("TX_CVT50_FOLSOM");
}

#[test]
fn the_licence_sits_beside_the_copies() {
    let licence = test_support::project_file("data/advisor/LICENSE-ADVISOR.txt");
    let text = std::fs::read_to_string(&licence).unwrap_or_else(|e| panic!("{licence:?}: {e}"));
    assert!(text.contains("Alliance for Sustainable Energy"));
    assert!(text.contains("Permission is hereby granted"));
}
