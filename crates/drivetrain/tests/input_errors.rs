//! Bad vehicle input: errors carry the slot (`engine.`, `motor.`, `drivetrain.`), rule and value.

mod common;

use common::advisor;
use drivetrain::{validate_json, LoadError, Powertrain, Toggles, VehicleFile};
use serde_json::{json, Value};

fn invalid(v: &Value) -> components::FieldError {
    let text = v.to_string();
    let a = VehicleFile::from_json("test.json", &text).expect_err("must be rejected");
    let b = validate_json("test.json", &text).expect_err("validate_json agrees");
    assert_eq!(a.to_string(), b.to_string());
    match a {
        LoadError::Invalid { source, .. } => source,
        other => panic!("expected Invalid, got {other}"),
    }
}

fn json_error(text: &str) -> (String, String) {
    match VehicleFile::from_json("test.json", text) {
        Err(LoadError::Json { path, message, .. }) => (path, message),
        other => panic!("expected a JSON error, got {other:?}"),
    }
}

fn civic_with_insight_engine() -> Value {
    let mut v = common::json("civic_ima_mt");
    v["engine"] = advisor::insight_engine(true);
    v
}

#[test]
fn fuel_map_cell_error_names_the_full_path() {
    let mut v = civic_with_insight_engine();
    v["engine"]["fuel_map_g_s"][3][7] = json!(-0.5);
    let text = v.to_string();
    let err = VehicleFile::from_json("test.json", &text).unwrap_err();
    assert_eq!(
        err.to_string(),
        "test.json: engine.fuel_map_g_s[3][7]: fuel rate must be finite and >= 0, got -0.5"
    );
    let err = validate_json("test.json", &text).unwrap_err();
    assert!(
        err.to_string().contains("engine.fuel_map_g_s[3][7]"),
        "{err}"
    );
}

#[test]
fn json_level_errors_name_where_they_happened() {
    let text = common::json("civic_ima_mt").to_string().replacen(
        "\"inertia_kg_m2\":0.14",
        "\"inertia_kg_m2\":1e999",
        1,
    );
    assert!(text.contains("1e999"));
    let (path, message) = json_error(&text);
    assert!(path.starts_with("engine"), "{path}");
    assert!(message.contains("out of range"), "{message}");

    let mut v = common::json("civic_ima_mt");
    v["engine"]["type"] = json!("rotary_engine");
    let (path, message) = json_error(&v.to_string());
    assert_eq!(path, "engine.type");
    assert!(
        message.contains("tabulated_engine") && message.contains("willans_engine"),
        "{message}"
    );

    let mut v = common::json("civic_ima_mt");
    v["battery"].as_object_mut().unwrap().remove("capacity_ah");
    let (path, message) = json_error(&v.to_string());
    assert_eq!(path, "battery");
    assert!(message.contains("missing field `capacity_ah`"), "{message}");

    let mut v = common::json("civic_ima_mt");
    v["motor"]["colour"] = json!("red");
    let (path, message) = json_error(&v.to_string());
    assert_eq!(path, "motor");
    assert!(message.contains("unknown field `colour`"), "{message}");

    let mut v = common::json("civic_ima_mt");
    v["body"]["spoiler"] = json!(true);
    let (path, message) = json_error(&v.to_string());
    assert_eq!(path, "body.spoiler");
    assert!(message.contains("unknown field"), "{message}");

    let (_, message) = json_error("{\"name\": \"x\",");
    assert!(message.contains("EOF"), "{message}");
}

#[test]
fn component_rules_are_prefixed_with_their_slot() {
    let cases: [(&str, &[&str], Value, &str); 6] = [
        ("body", &["mass_kg"], json!(-1.0), "body.mass_kg"),
        (
            "transmission",
            &["gearbox_efficiency"],
            json!(1.2),
            "transmission.gearbox_efficiency",
        ),
        (
            "battery",
            &["max_discharge_power_w"],
            json!(40_000.0),
            "battery.max_discharge_power_w",
        ),
        (
            "motor",
            &["speed_breakpoints_rad_s"],
            json!([0.0, 314.0, 104.0, 628.0]),
            "motor.speed_breakpoints_rad_s[2]",
        ),
        (
            "engine",
            &["fmep_pa"],
            json!([-1.0, 0.0, 0.0]),
            "engine.fmep_pa[0]",
        ),
        (
            "clutch",
            &["engage_wheel_speed_rad_s"],
            json!(-2.0),
            "clutch.engage_wheel_speed_rad_s",
        ),
    ];
    for (slot, keys, value, path) in cases {
        let mut v = common::json("civic_ima_mt");
        v[slot][keys[0]] = value.clone();
        let err = invalid(&v);
        assert_eq!(err.path, path);
        assert!(!err.rule.is_empty());
        assert!(err.to_string().starts_with(&format!("{path}: ")), "{err}");
    }
    let mut v = common::json("civic_ima_mt");
    v["motor"] = advisor::insight_motor();
    v["motor"]["efficiency_map"][4][2] = json!(0.0);
    let err = invalid(&v);
    assert_eq!(
        err.to_string(),
        "motor.efficiency_map[4][2]: efficiency must be in (0, 1], got 0"
    );
}

fn assembly_error(v: &Value) -> components::FieldError {
    let file = common::parse(v);
    Powertrain::assemble(file).expect_err("assembly must refuse")
}

#[test]
fn assembly_cross_checks_name_the_slot() {
    // No battery (the paper's S*) assembles: the motor turns idle with the shaft.
    let mut v = common::json("civic_ima_mt");
    v.as_object_mut().unwrap().remove("battery");
    let car = Powertrain::assemble(common::parse(&v)).expect("a motor without a battery");
    let layout = car.layout(&drivetrain::Toggles::default(), drivetrain::GearMode::Cycle);
    assert!(layout.machine_slots().is_empty() && !car.is_hybrid());

    let mut v = common::json("civic_ima_mt");
    v.as_object_mut().unwrap().remove("motor");
    assert_eq!(assembly_error(&v).path, "drivetrain.motor");

    let mut v = common::json("civic_ima_mt");
    v["motor"]["rated_voltage_v"] = json!(288.0);
    let err = assembly_error(&v);
    assert_eq!(
        (err.path.as_str(), err.value.as_str()),
        ("drivetrain.motor", "288")
    );
    assert!(err.rule.contains("does not match"), "{err}");

    let mut v = common::json("civic_ima_mt");
    v["battery"]["max_discharge_power_w"] = json!(8000.0);
    // A battery weaker than its motor is a car, not an error (issue 29): the machine is
    // held to what the battery gives, and the car says by how much.
    let car = Powertrain::assemble(common::parse(&v)).expect("assembles");
    assert_eq!(car.battery_limits_motor_w(), Some((10_000.0, 8000.0, 0.3)));

    let mut v = common::json("civic_ima_cvt");
    v["architecture"] = json!({"type": "parallel"});
    assert_eq!(assembly_error(&v).path, "transmission.type");
    let mut v = common::json("civic_ima_mt");
    v["architecture"] = json!({"type": "cvt"});
    assert_eq!(assembly_error(&v).path, "transmission.type");

    let mut v = common::json("civic_ima_mt");
    v.as_object_mut().unwrap().remove("clutch");
    assert_eq!(assembly_error(&v).path, "drivetrain.clutch");

    let mut v = common::json("civic_ima_mt");
    v["transmission"]["gear_ratios"] = json!([0.9, 0.8, 0.7, 0.6, 0.5]);
    assert_eq!(
        assembly_error(&v).path,
        "drivetrain.transmission.gear_ratios[0]"
    );
}

#[test]
fn advisor_insight_engine_swaps_into_the_civic() {
    let fc = advisor::insight_engine(true);
    let car = Powertrain::assemble(common::parse(&civic_with_insight_engine()))
        .unwrap_or_else(|e| panic!("the Insight engine should fit: {e}"));
    let ws = advisor::nums(&fc, "speed_breakpoints_rad_s");
    let ts = advisor::nums(&fc, "torque_breakpoints_nm");
    let fuel = advisor::table(&fc, "fuel_map_g_s");
    assert_eq!(car.engine().min_speed_rad_s(), ws[0]);
    assert_eq!(
        car.engine().fuel_rate_g_s(ws[4], ts[5]).unwrap(),
        fuel[4][5]
    );
    // A steady step in a gear whose shaft speed is a map breakpoint: fuel is the map's.
    let t = Toggles::model("V").unwrap();
    let r = common::gear_ratio(&car, 3);
    let fd = car.transmission().final_drive_ratio();
    let v = ws[4] / (r * fd) * car.body().wheel_radius_m;
    let step = cycles::Step {
        k: 0,
        speed_m_s: v,
        accel_m_s2: 0.0,
        v_start_m_s: v,
        v_end_m_s: v,
        grade: 0.0,
        gear: Some(3),
        distance_m: v,
    };
    let layout = car.layout(&t, drivetrain::GearMode::Cycle);
    let p = layout.step_of(step, Some(3)).at(0.0, true, 0.5).unwrap();
    approx::assert_relative_eq!(p.engine_speed_rad_s, ws[4], max_relative = 1e-12);
    let expect = car
        .engine()
        .fuel_rate_g_s(ws[4], p.engine_torque_nm)
        .unwrap();
    assert_eq!(p.fuel_g_s, expect);
    assert!(p.engine_torque_nm > ts[0] && p.fuel_g_s > fuel[4][0]);
}

#[test]
fn advisor_insight_motor_swaps_into_the_civic() {
    let mut v = common::json("civic_ima_mt");
    v["motor"] = advisor::insight_motor();
    let car = Powertrain::assemble(common::parse(&v)).unwrap_or_else(|e| panic!("{e}"));
    let m = car.motor().unwrap();
    assert!(m.efficiency(300.0, 20.0).unwrap() > 0.8);
}

#[test]
fn trailing_comma_names_the_enclosing_object_not_a_question_mark() {
    let text = common::json("civic_ima_mt").to_string();
    let in_body = text.replacen("\"wheel_radius_m\":0.31}", "\"wheel_radius_m\":0.31,}", 1);
    assert_ne!(in_body, text);
    let (path, message) = json_error(&in_body);
    assert_eq!(path, "body", "{message}");
    assert!(message.contains("trailing comma"), "{message}");
    let top = format!("{},}}", &text[..text.len() - 1]);
    let (path, message) = json_error(&top);
    assert_eq!(path, "(top level)", "{message}");
}
