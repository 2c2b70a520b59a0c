//! Plausibility warnings: none on the shipped data, and each likely mistake named.

mod common;

use common::advisor;
use components::{plausible, Battery, Engine, Motor};
use serde_json::{json, Value};

fn engine_warnings(v: &Value) -> Vec<String> {
    let e: Box<dyn Engine> = serde_json::from_value(v.clone()).expect("parses");
    let m = e.map().expect("valid: a warning is not an error");
    plausible::engine(&m)
        .iter()
        .map(ToString::to_string)
        .collect()
}

fn motor_warnings(v: &Value) -> Vec<String> {
    let m: Box<dyn Motor> = serde_json::from_value(v.clone()).expect("parses");
    let map = m.map().expect("valid");
    plausible::motor(&map, m.rated_voltage_v())
        .iter()
        .map(ToString::to_string)
        .collect()
}

fn battery_warnings(v: &Value) -> Vec<String> {
    let b: Box<dyn Battery> = serde_json::from_value(v.clone()).expect("parses");
    let model = b.model().expect("valid");
    plausible::battery(&model, v["capacity_ah"].as_f64())
        .iter()
        .map(ToString::to_string)
        .collect()
}

#[test]
fn shipped_presets_and_advisor_copies_warn_nothing() {
    for name in common::preset_names() {
        let v = common::preset(&name);
        if v["engine"].is_object() {
            assert_eq!(
                engine_warnings(&v["engine"]),
                Vec::<String>::new(),
                "{name}"
            );
        }
        if v["motor"].is_object() {
            assert_eq!(motor_warnings(&v["motor"]), Vec::<String>::new(), "{name}");
        }
        if v["battery"].is_object() {
            assert_eq!(
                battery_warnings(&v["battery"]),
                Vec::<String>::new(),
                "{name}"
            );
        }
    }
    assert!(engine_warnings(&advisor::insight_engine(true)).is_empty());
    assert!(motor_warnings(&advisor::insight_motor()).is_empty());
    assert!(engine_warnings(&common::small_engine()).is_empty());
}

/// ADVISOR's 749 g/l is a range error of the kind (with the unit); a value inside the kind's
/// range that no fuel has is a warning.
#[test]
fn density_and_heating_value_no_fuel_has_are_named() {
    let mut e = advisor::insight_engine(true);
    e["fuel_density_kg_l"] = json!(749.0);
    let parsed: Box<dyn Engine> = serde_json::from_value(e.clone()).unwrap();
    let err = parsed.map().expect_err("g/l is a range error");
    assert_eq!(err.path, "fuel_density_kg_l");
    e["fuel_density_kg_l"] = json!(1.5);
    let w = engine_warnings(&e);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with("fuel_density_kg_l: 1.5 kg/l"), "{w:?}");
    let mut e = advisor::insight_engine(true);
    e["lhv_j_g"] = json!(4260.0);
    let w = engine_warnings(&e);
    assert!(
        w.iter().any(|m| m.starts_with("lhv_j_g: 4260 J/g")),
        "{w:?}"
    );
}

#[test]
fn transposed_square_map_is_named() {
    let mut e = advisor::insight_engine(true);
    let rows = advisor::table(&e, "fuel_map_g_s");
    let n = rows.len();
    assert_eq!(n, rows[0].len(), "the Insight map is square (12 x 12)");
    let t: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| rows[j][i]).collect())
        .collect();
    e["fuel_map_g_s"] = json!(t);
    let w = engine_warnings(&e);
    assert!(w.iter().any(|m| m.contains("looks transposed")), "{w:?}");
}

#[test]
fn a_power_only_engines_no_load_fuel_is_no_falling_map_but_a_tabulated_one_is() {
    // FASTSim's Fusion braking with 700 W of auxiliaries: 0.125 g/s at no load, far above the
    // curve's fuel at the first torque node (13 W). Stated apart, so no warning.
    let mut e = common::fusion_engine();
    e["idle_fuel_g_s"] = json!(0.125);
    assert_eq!(engine_warnings(&e), Vec::<String>::new());
    // The same map written out point by point: its zero-torque column above the next is a
    // map whose fuel falls with torque, and says so.
    let fusion: Box<dyn Engine> = serde_json::from_value(e).unwrap();
    let m = fusion.map().unwrap();
    let (xs, ys) = (m.fuel_g_s.xs(), m.fuel_g_s.ys());
    let rows: Vec<Vec<f64>> = (0..xs.len())
        .map(|i| (0..ys.len()).map(|j| m.fuel_g_s.values()[(i, j)]).collect())
        .collect();
    let wot: Vec<f64> = xs.iter().map(|&w| m.max_torque_nm(w).unwrap()).collect();
    let tabulated = json!({
        "type": "tabulated_engine",
        "speed_breakpoints_rad_s": xs,
        "torque_breakpoints_nm": ys,
        "fuel_map_g_s": rows,
        "wot_torque_nm": wot,
        "drag_torque_nm": vec![0.0; xs.len()],
        "inertia_kg_m2": 0.1,
        "idle_speed_rad_s": xs[0],
        "lhv_j_g": 43200.0
    });
    // Every speed's first torque step falls, and the flat column counts again along speed.
    let w = engine_warnings(&tabulated);
    let falls = format!("at {} neighbouring grid points", 2 * xs.len() - 1);
    assert!(
        w.iter()
            .any(|m| m.contains("fuel falls with rising torque") && m.contains(&falls)),
        "{w:?}"
    );
}

#[test]
fn bsfc_outside_what_engines_do_is_named() {
    let scaled = |k: f64| {
        let mut e = advisor::insight_engine(true);
        let rows: Vec<Vec<f64>> = advisor::table(&e, "fuel_map_g_s")
            .iter()
            .map(|r| r.iter().map(|v| v * k).collect())
            .collect();
        e["fuel_map_g_s"] = json!(rows);
        e["idle_fuel_g_s"] = json!(0.1 * k);
        engine_warnings(&e)
    };
    // Forty times too thirsty (within the kind's range of fuel rates).
    let w = scaled(40.0);
    assert!(
        w.iter().any(|m| m.contains("far below what engines do")),
        "{w:?}"
    );
    // A map a third of ADVISOR's: brake efficiency above 1.
    let w = scaled(0.3);
    assert!(w.iter().any(|m| m.contains("above 1")), "{w:?}");
    let w = scaled(0.7);
    assert!(
        w.iter().any(|m| m.contains("beyond what engines do")),
        "{w:?}"
    );
}

#[test]
fn motor_and_battery_unit_slips_are_named() {
    let mut m = common::small_motor();
    m["efficiency_map"] = json!([
        [0.99, 0.995, 0.99],
        [0.99, 0.995, 0.99],
        [0.99, 0.995, 0.99]
    ]);
    m["max_power_w"] = json!(10.0);
    let w = motor_warnings(&m);
    assert!(
        w.iter()
            .any(|s| s.starts_with("efficiency_map: peak efficiency")),
        "{w:?}"
    );
    assert!(w.iter().any(|s| s.starts_with("max_power_w")), "{w:?}");

    let mut b = common::preset("civic_ima_mt")["battery"].clone();
    b["energy_capacity_j"] = json!(3100.0);
    let w = battery_warnings(&b);
    assert!(
        w.iter().any(|s| s.starts_with("energy_capacity_j")),
        "{w:?}"
    );
}
