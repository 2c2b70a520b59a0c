//! Presets and the registry as the drivetrain sees it: loading, resolving, `validate_json`.

mod common;

use drivetrain::{validate_json, LoadError, Powertrain, VehicleFile, PRESETS};
use std::path::PathBuf;

fn vehicles_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../vehicles")
}

#[test]
fn the_architectures_listed_are_the_layouts_typetag_registered() {
    let msg = match serde_json::from_str::<Box<dyn drivetrain::Architecture>>(r#"{"type": "-"}"#) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("`-` is no layout"),
    };
    let list = msg.split_once("expected").map_or("", |(_, r)| r);
    let list = list.split(" at line").next().unwrap_or("");
    let accepted: std::collections::BTreeSet<&str> = list.split('`').skip(1).step_by(2).collect();
    let listed: std::collections::BTreeSet<&str> = components::kinds()
        .iter()
        .filter(|k| k.role == "architecture")
        .map(|k| k.tag)
        .collect();
    assert!(
        listed.contains("parallel") && listed.contains("cvt"),
        "{listed:?}"
    );
    assert_eq!(listed, accepted);
}

#[test]
fn every_preset_loads_validates_and_assembles() {
    let mut on_disk: Vec<String> = std::fs::read_dir(vehicles_dir())
        .unwrap()
        .filter_map(|e| e.ok()?.path().file_stem()?.to_str().map(str::to_owned))
        .collect();
    on_disk.sort();
    let mut names: Vec<String> = PRESETS.iter().map(|(n, _)| n.to_string()).collect();
    names.sort();
    assert_eq!(names, on_disk, "every file in vehicles/ is a preset");
    for (name, text) in PRESETS {
        let v = VehicleFile::from_json(name, text).unwrap_or_else(|e| panic!("{e}"));
        v.validate().unwrap();
        // The first line names the vehicle; the part references follow, one per line.
        let label = validate_json(name, text).unwrap();
        assert_eq!(
            label.lines().next(),
            Some(format!("vehicle {}", v.name).as_str())
        );
        assert_eq!(label.lines().count(), 1 + v.parts.len(), "{label}");
        let car = Powertrain::assemble(v).unwrap_or_else(|e| panic!("{name}: {e}"));
        let hybrid = common::HYBRID.contains(&name)
            || common::HYBRID_MEASURED_MAPS.contains(&name)
            || common::POWER_SPLIT.contains(&name);
        assert_eq!(car.is_hybrid(), hybrid, "{name}");
        assert!(
            hybrid || common::CONVENTIONAL.contains(&name),
            "{name} listed"
        );
    }
}

#[test]
fn resolve_by_name_and_by_path() {
    let by_name = VehicleFile::resolve("civic_ima_mt").unwrap();
    let path = vehicles_dir().join("civic_ima_mt.json");
    let by_path = VehicleFile::resolve(path.to_str().unwrap()).unwrap();
    assert_eq!(by_name.name, by_path.name);
    assert_eq!(by_name.body, by_path.body);
    match VehicleFile::resolve("civic_warp_drive") {
        Err(LoadError::NotFound { name, presets }) => {
            assert_eq!(name, "civic_warp_drive");
            for (p, _) in PRESETS {
                assert!(presets.contains(p), "{presets} lists {p}");
            }
        }
        other => panic!("expected NotFound, got {other:?}"),
    }
    // A directory exists but is no file: an I/O error naming it, no panic.
    let dir = vehicles_dir();
    match VehicleFile::resolve(dir.to_str().unwrap()) {
        Err(LoadError::Io { file, .. }) => assert_eq!(file, dir),
        other => panic!("expected Io, got {other:?}"),
    }
}

#[test]
fn validate_json_checks_a_single_component_of_each_kind() {
    let mut seen = Vec::new();
    for (name, _) in PRESETS {
        let v = common::json(name);
        for role in [
            "architecture",
            "engine",
            "motor",
            "battery",
            "transmission",
            "clutch",
        ] {
            // A part reference is no component by itself (`part_refs.rs` checks those).
            if !v[role].is_object() || v[role].get("part").is_some() {
                continue;
            }
            let tag = v[role]["type"].as_str().unwrap().to_string();
            let got = validate_json("part.json", &v[role].to_string())
                .unwrap_or_else(|e| panic!("{name} {role}: {e}"));
            assert_eq!(got, format!("{role} {tag}"));
            seen.push((role, tag));
        }
    }
    assert!(seen.contains(&("transmission", "cvt".into())));
    assert!(seen.contains(&("architecture", "cvt".into())));
    // A CVT transmission that breaks a rule gets the transmission's error, not the layout's.
    let mut cvt = common::json("civic_ima_cvt")["transmission"].clone();
    cvt["ratio_max"] = serde_json::json!(0.1);
    match validate_json("cvt.json", &cvt.to_string()) {
        Err(LoadError::Invalid { source, .. }) => assert_eq!(source.path, "ratio_max"),
        other => panic!("expected Invalid, got {other:?}"),
    }
}

#[test]
fn validate_json_unknown_type_and_shapeless_text() {
    match validate_json("x.json", r#"{"type": "flux_capacitor"}"#) {
        Err(LoadError::Json { path, message, .. }) => {
            assert_eq!(path, "type");
            assert!(message.contains("flux_capacitor"), "{message}");
            for k in components::kinds() {
                assert!(message.contains(k.tag), "{message} lists {}", k.tag);
            }
            // `cvt` is both a transmission and an architecture: listed once.
            let cvt = message.split([' ', ',']).filter(|t| *t == "cvt").count();
            assert_eq!(cvt, 1, "{message}");
        }
        other => panic!("expected Json, got {other:?}"),
    }
    match validate_json("x.json", r#"{"mass_kg": 1000}"#) {
        Err(LoadError::Json { message, .. }) => assert!(message.contains("neither"), "{message}"),
        other => panic!("expected Json, got {other:?}"),
    }
    match validate_json("x.json", "[1, 2") {
        Err(e @ LoadError::Json { .. }) => assert!(e.to_string().starts_with("x.json: "), "{e}"),
        other => panic!("expected Json, got {other:?}"),
    }
}
