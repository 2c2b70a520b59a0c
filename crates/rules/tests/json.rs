//! Controllers as JSON: the thesis defaults round-trip, kinds are registered, bad input is
//! an error, never a panic.

use rules::{ChargeSustaining, Controller, PowerSplit, RegionMode, TorqueSplit};

#[test]
fn power_split_defaults_round_trip() {
    let c: Box<dyn Controller> = Box::new(PowerSplit::default());
    let json = serde_json::to_string(&c).unwrap();
    assert!(
        json.starts_with(r#"{"type":"power_split","regions":["#),
        "{json}"
    );
    let back: Box<dyn Controller> = serde_json::from_str(&json).unwrap();
    assert_eq!(serde_json::to_string(&back).unwrap(), json);
    // The thesis's table (§6.1).
    let ps = PowerSplit::default();
    let bounds: Vec<_> = ps.regions.iter().map(|r| r.below).collect();
    assert_eq!(
        bounds,
        vec![Some(5200.0), Some(12000.0), Some(25000.0), None]
    );
    let modes: Vec<_> = ps.regions.iter().map(|r| r.mode).collect();
    assert_eq!(
        modes,
        vec![
            RegionMode::MotorOnly,
            RegionMode::Charge,
            RegionMode::Engine,
            RegionMode::Assist
        ]
    );
    // -0.4 (P_v - 1000) and 0.66 (P_v - 25000).
    let ch = ps.regions[1];
    assert!((ch.slope + 0.4).abs() < 1e-12 && (ch.intercept - 400.0).abs() < 1e-9);
    let ma = ps.regions[3];
    assert!((ma.slope - 0.66).abs() < 1e-12 && (ma.intercept + 16500.0).abs() < 1e-9);
}

#[test]
fn a_bare_tag_gives_the_defaults() {
    let c: Box<dyn Controller> = serde_json::from_str(r#"{"type":"power_split"}"#).unwrap();
    let d: Box<dyn Controller> = Box::new(PowerSplit::default());
    assert_eq!(
        serde_json::to_string(&c).unwrap(),
        serde_json::to_string(&d).unwrap()
    );
    let t: Box<dyn Controller> = serde_json::from_str(r#"{"type":"torque_split"}"#).unwrap();
    assert_eq!(t.tag(), "torque_split");
}

#[test]
fn charge_sustaining_wraps_any_controller() {
    let cs = ChargeSustaining::new(Box::new(TorqueSplit::default()));
    let c: Box<dyn Controller> = Box::new(cs);
    let json = serde_json::to_string(&c).unwrap();
    assert!(json.contains(r#""type":"charge_sustaining""#), "{json}");
    assert!(json.contains(r#""inner":{"type":"torque_split""#), "{json}");
    assert!(!json.contains("recovering"), "runtime state leaked: {json}");
    let back: Box<dyn Controller> = serde_json::from_str(&json).unwrap();
    assert_eq!(back.tag(), "charge_sustaining");
    let c: Box<dyn Controller> =
        serde_json::from_str(r#"{"type":"charge_sustaining","inner":{"type":"power_split"}}"#)
            .unwrap();
    assert!(c.validate().is_ok());
}

#[test]
fn kinds_are_registered_as_controllers() {
    let kinds = components::kinds();
    for tag in ["power_split", "torque_split", "charge_sustaining"] {
        // Tags are unique per role: `power_split` is also a layout.
        assert!(
            kinds.iter().any(|k| k.tag == tag && k.role == "controller"),
            "{tag}"
        );
    }
}

#[test]
fn bad_descriptions_are_errors() {
    for bad in [
        r#"{"type":"power_split","regionz":[]}"#,
        r#"{"type":"power_split","regions":[{"mode":"turbo"}]}"#,
        r#"{"type":"no_such_controller"}"#,
        r#"{"type":"charge_sustaining"}"#,
        r#"not json"#,
    ] {
        assert!(rules::controller_from_json(bad).is_err(), "{bad}");
    }
    // Parsed but invalid: bounds out of order, an unbounded region before the last.
    for bad in [
        r#"{"type":"power_split","regions":[{"below":5,"mode":"engine"},{"below":1,"mode":"charge"},{"mode":"engine"}]}"#,
        r#"{"type":"torque_split","regions":[{"mode":"engine"},{"mode":"charge"}]}"#,
        r#"{"type":"torque_split","regions":[]}"#,
        r#"{"type":"charge_sustaining","inner":{"type":"power_split"},"soc_low":0.5,"soc_release":0.4}"#,
    ] {
        let e = rules::controller_from_json(bad).unwrap_err();
        assert!(
            matches!(e, rules::RulesError::Parameter { .. }),
            "{bad}: {e}"
        );
    }
}

#[test]
fn names_and_files_resolve() {
    for name in rules::CONTROLLER_NAMES {
        assert!(rules::controller_by_name_or_path(name).is_ok(), "{name}");
    }
    let dir = std::env::temp_dir().join(format!("rules-json-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("rules.json");
    std::fs::write(&path, r#"{"type":"torque_split"}"#).unwrap();
    let c = rules::controller_by_name_or_path(path.to_str().unwrap()).unwrap();
    assert_eq!(c.tag(), "torque_split");
    std::fs::write(&path, r#"{"type":"torque_split","x":1}"#).unwrap();
    let e = rules::controller_by_name_or_path(path.to_str().unwrap()).unwrap_err();
    assert!(e.to_string().contains("rules.json"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(rules::controller_by_name_or_path("/no/such/file.json").is_err());
}
