//! Bad component input: each class gives its own structured error (path, rule, value), never a panic.

mod common;

use components::{
    Battery, Engine, FieldError, InternalResistanceBattery, Motor, TabulatedEngine, Transmission,
};
use serde_json::{json, Value};

fn engine_err(v: Value) -> String {
    serde_json::from_value::<Box<dyn Engine>>(v)
        .expect_err("must not parse")
        .to_string()
}

fn field_err_engine(v: Value) -> FieldError {
    let e: Box<dyn Engine> = serde_json::from_value(v).expect("parses");
    let err = e.validate().expect_err("must not validate");
    assert_eq!(Some(&err), e.map().err().as_ref(), "validate and map agree");
    err
}

#[test]
fn bad_json_syntax_is_a_syntax_error() {
    let err = serde_json::from_str::<Box<dyn Engine>>(r#"{"type": "tabulated_engine", "#)
        .expect_err("truncated");
    assert!(err.to_string().contains("EOF while parsing"), "{err}");
    let err = serde_json::from_str::<Box<dyn Engine>>(r#"{"type": tabulated_engine}"#)
        .expect_err("unquoted");
    assert!(err.to_string().contains("expected ident"), "{err}");
    assert_eq!((err.line(), err.column()), (1, 11), "{err}");
}

#[test]
fn unknown_type_lists_the_known_tags() {
    let msg = engine_err(json!({"type": "rotary_engine", "inertia_kg_m2": 0.1}));
    for want in ["rotary_engine", "tabulated_engine", "willans_engine"] {
        assert!(msg.contains(want), "{msg}");
    }
    let err = serde_json::from_value::<Box<dyn Motor>>(json!({"inertia_kg_m2": 0.1}))
        .expect_err("no type");
    assert!(err.to_string().contains("type"), "{err}");
}

#[test]
fn missing_and_extra_fields_are_named() {
    let mut e = common::small_engine();
    e.as_object_mut().unwrap().remove("inertia_kg_m2");
    let msg = engine_err(e);
    assert!(msg.contains("missing field `inertia_kg_m2`"), "{msg}");

    let mut e = common::small_engine();
    e["turbo_boost_bar"] = json!(1.2);
    let msg = engine_err(e);
    assert!(msg.contains("unknown field `turbo_boost_bar`"), "{msg}");

    let mut m = common::preset("civic_ima_mt")["motor"].clone();
    m["colour"] = json!("red");
    let err = serde_json::from_value::<Box<dyn Motor>>(m).expect_err("extra field");
    assert!(err.to_string().contains("unknown field `colour`"), "{err}");
}

#[test]
fn overflowing_number_is_a_parse_error_not_infinity() {
    let text = common::small_engine()
        .to_string()
        .replace("\"inertia_kg_m2\":0.1", "\"inertia_kg_m2\":1e999");
    assert!(text.contains("1e999"));
    let err = serde_json::from_str::<Box<dyn Engine>>(&text).expect_err("1e999");
    assert!(err.to_string().contains("out of range"), "{err}");
}

#[test]
fn negative_fuel_rate_names_cell_rule_and_value() {
    let mut e = common::small_engine();
    e["fuel_map_g_s"][1][2] = json!(-0.25);
    let err = field_err_engine(e);
    assert_eq!(err.path, "fuel_map_g_s[1][2]");
    assert_eq!(err.rule, "fuel rate must be finite and >= 0");
    assert_eq!(err.value, "-0.25");
    assert_eq!(
        err.within("engine").to_string(),
        "engine.fuel_map_g_s[1][2]: fuel rate must be finite and >= 0, got -0.25"
    );
}

#[test]
fn non_finite_values_are_rejected_with_their_value() {
    let e: TabulatedEngine = serde_json::from_value({
        let mut v = common::small_engine();
        v.as_object_mut().unwrap().remove("type");
        v
    })
    .expect("struct parses");
    let mut nan = e.clone();
    nan.fuel_map_g_s[0][1] = f64::NAN;
    let err = nan.validate().expect_err("NaN fuel");
    assert_eq!(
        (err.path.as_str(), err.value.as_str()),
        ("fuel_map_g_s[0][1]", "NaN")
    );
    assert!(err.rule.contains("finite"), "{err}");
    let mut inf = e.clone();
    inf.inertia_kg_m2 = f64::INFINITY;
    let err = inf.validate().expect_err("infinite inertia");
    assert_eq!(
        (err.path.as_str(), err.value.as_str()),
        ("inertia_kg_m2", "inf")
    );
    let mut bp = e;
    bp.speed_breakpoints_rad_s[2] = f64::NAN;
    let err = bp.validate().expect_err("NaN breakpoint");
    assert_eq!(err.path, "speed_breakpoints_rad_s[2]");
}

#[test]
fn non_monotone_breakpoints_and_short_rows() {
    let mut e = common::small_engine();
    e["torque_breakpoints_nm"] = json!([0.0, 60.0, 60.0]);
    let err = field_err_engine(e);
    assert_eq!(err.path, "torque_breakpoints_nm[2]");
    assert!(err.rule.contains("strictly increasing"), "{err}");

    let mut m = common::small_motor();
    m["speed_breakpoints_rad_s"] = json!([0.0, 300.0, 200.0]);
    let m: Box<dyn Motor> = serde_json::from_value(m).unwrap();
    let err = m.validate().expect_err("decreasing speeds");
    assert_eq!(err.path, "speed_breakpoints_rad_s[2]");

    let mut e = common::small_engine();
    e["fuel_map_g_s"][2] = json!([0.3, 1.0]);
    let err = field_err_engine(e);
    assert_eq!(
        (err.path.as_str(), err.value.as_str()),
        ("fuel_map_g_s[2]", "2 values")
    );

    let mut e = common::small_engine();
    e["speed_breakpoints_rad_s"] = json!([]);
    e["fuel_map_g_s"] = json!([]);
    let err = field_err_engine(e);
    assert_eq!(err.path, "speed_breakpoints_rad_s");
    assert!(err.rule.contains("at least 2"), "{err}");
}

#[test]
fn efficiencies_must_lie_in_zero_one() {
    let mut t = common::preset("civic_ima_mt")["transmission"].clone();
    t["gearbox_efficiency"] = json!(1.2);
    let t: Box<dyn Transmission> = serde_json::from_value(t).unwrap();
    let err = t.validate().expect_err("1.2");
    assert_eq!(
        err.to_string(),
        "gearbox_efficiency: efficiency must be in (0, 1], got 1.2"
    );

    let mut m = common::small_motor();
    m["efficiency_map"][1][2] = json!(0.0);
    let m: Box<dyn Motor> = serde_json::from_value(m).unwrap();
    let err = m.validate().expect_err("efficiency 0");
    assert_eq!(
        (err.path.as_str(), err.rule.as_str(), err.value.as_str()),
        ("efficiency_map[1][2]", "efficiency must be in (0, 1]", "0")
    );

    let mut c = common::preset("civic_ima_cvt")["transmission"].clone();
    c["final_drive_efficiency"] = json!(0.0);
    let c: Box<dyn Transmission> = serde_json::from_value(c).unwrap();
    assert_eq!(c.validate().unwrap_err().path, "final_drive_efficiency");
}

#[test]
fn gears_must_get_taller() {
    let mut t = common::preset("civic_ima_mt")["transmission"].clone();
    t["gear_ratios"] = json!([3.4, 1.9, 2.0]);
    let t: Box<dyn Transmission> = serde_json::from_value(t).unwrap();
    let err = t.validate().expect_err("2.0 after 1.9");
    assert_eq!(
        (err.path.as_str(), err.value.as_str()),
        ("gear_ratios[2]", "2")
    );
}

#[test]
fn battery_discharge_beyond_voc_squared_over_4r() {
    let b: InternalResistanceBattery = serde_json::from_value({
        let mut v = common::preset("civic_ima_mt")["battery"].clone();
        v.as_object_mut().unwrap().remove("type");
        v
    })
    .unwrap();
    let m = b.model().expect("preset is valid");
    // The smallest V_oc²/4R over the SOC window the validation checks.
    let cap = [b.soc_min, b.soc_initial, b.soc_max]
        .iter()
        .map(|s| m.voc_v.eval(*s).powi(2) / (4.0 * m.r_discharge_ohm.eval(*s)))
        .fold(f64::INFINITY, f64::min);
    let mut ok = b.clone();
    ok.max_discharge_power_w = cap * 0.999;
    assert!(ok.validate().is_ok());
    let mut bad = b;
    bad.max_discharge_power_w = cap * 1.001;
    let err = bad.validate().expect_err("beyond V²/4R");
    assert_eq!(err.path, "max_discharge_power_w");
    assert!(err.rule.contains("V_oc²/4R"), "{err}");
}

#[test]
fn battery_window_rules() {
    let mut v = common::preset("civic_ima_mt")["battery"].clone();
    v["soc_initial"] = json!(0.9);
    let b: Box<dyn Battery> = serde_json::from_value(v).unwrap();
    let err = b.validate().expect_err("start outside window");
    assert_eq!(
        (err.path.as_str(), err.value.as_str()),
        ("soc_initial", "0.9")
    );
    let mut v = common::preset("civic_ima_mt")["battery"].clone();
    v["soc_max"] = json!(0.3);
    let b: Box<dyn Battery> = serde_json::from_value(v).unwrap();
    assert_eq!(b.validate().unwrap_err().path, "soc_max");
}

#[test]
fn motor_torque_map_must_reach_zero_torque() {
    let mut m = common::small_motor();
    m["torque_breakpoints_nm"] = json!([-40.0, -20.0, -5.0]);
    let m: Box<dyn Motor> = serde_json::from_value(m).unwrap();
    let err = m.validate().expect_err("no zero torque");
    assert_eq!(err.path, "torque_breakpoints_nm");
}
