//! The power-efficiency kinds (FASTSim 3.1's curves over the fraction of peak power): the map
//! reproduces the curve at its nodes and closely between them, input power rises with output,
//! any speed burns the same at the same power, and bad values are refused with their field.

mod common;

use components::{Engine, EngineLimit, EngineMap};
use serde_json::Value;

fn engine(v: &Value) -> Result<EngineMap, String> {
    let e: Box<dyn Engine> = serde_json::from_value(v.clone()).map_err(|e| e.to_string())?;
    e.map().map_err(|e| e.to_string())
}

fn curve(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// η(x) of the curve, linear between nodes (what FASTSim's `Linear` strategy does).
fn eta(xs: &[f64], es: &[f64], x: f64) -> f64 {
    let k = xs.partition_point(|v| *v <= x).clamp(1, xs.len() - 1);
    let f = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
    es[k - 1] + f * (es[k] - es[k - 1])
}

#[test]
fn fuel_power_times_efficiency_is_the_power_at_the_curve_nodes() {
    let v = common::fusion_engine();
    let m = engine(&v).unwrap();
    let (xs, es) = (curve(&v, "power_fractions"), curve(&v, "efficiencies"));
    let p_max = v["max_power_w"].as_f64().unwrap();
    // At several speeds, the torque that gives each node's power.
    for w in [20.0, 57.3, 150.0, 400.0, 999.0] {
        for (x, e) in xs.iter().zip(&es).skip(1) {
            let p = x * p_max;
            let fuel_w = m.fuel_rate_g_s(w, p / w).unwrap() * 43200.0;
            let rel = (fuel_w * e / p - 1.0).abs();
            // Between grid nodes the map is bilinear; map_step 0.02 keeps it within 0.2 %
            // (most at the curve's kinks, which fall between grid nodes).
            assert!(rel < 2e-3, "ω {w}, x {x}: fuel power × η / P - 1 = {rel:e}");
        }
    }
}

#[test]
fn the_map_equals_the_curve_on_its_own_grid_nodes_and_is_close_between() {
    let v = common::fusion_engine();
    let m = engine(&v).unwrap();
    let (xs, es) = (curve(&v, "power_fractions"), curve(&v, "efficiencies"));
    let exact = |p: f64| p / (eta(&xs, &es, p / 130500.0) * 43200.0);
    let (ws, ts) = (m.fuel_g_s.xs().to_vec(), m.fuel_g_s.ys().to_vec());
    let mut worst: f64 = 0.0;
    for w in ws.iter().step_by(7) {
        for t in ts.iter().skip(1).step_by(5) {
            let p = w * t;
            if p > 130500.0 {
                continue;
            }
            let got = m.fuel_rate_g_s(*w, *t).unwrap();
            assert!((got / exact(p) - 1.0).abs() < 1e-12, "node ({w}, {t})");
            // Half-way to the next nodes in both directions.
            let (w2, t2) = (w * 1.01, t * 1.01);
            if w2 * t2 < 130500.0 && w2 < 1000.0 {
                let rel = (m.fuel_rate_g_s(w2, t2).unwrap() / exact(w2 * t2) - 1.0).abs();
                worst = worst.max(rel);
            }
        }
    }
    assert!(worst < 2e-3, "worst relative error between nodes {worst:e}");
}

#[test]
fn fuel_rises_with_power_and_not_with_speed() {
    let m = engine(&common::fusion_engine()).unwrap();
    let mut last = 0.0;
    for i in 1..=200 {
        let p = 130500.0 * f64::from(i) / 200.0;
        let at_low = m.fuel_rate_g_s(150.0, p / 150.0).unwrap();
        let at_high = m.fuel_rate_g_s(700.0, p / 700.0).unwrap();
        assert!(at_low > last, "fuel must rise with power at {p} W");
        assert!(
            (at_low / at_high - 1.0).abs() < 2e-3,
            "{p} W: {at_low} vs {at_high}"
        );
        last = at_low;
    }
}

#[test]
fn full_load_is_peak_power_or_the_torque_limit() {
    let m = engine(&common::fusion_engine()).unwrap();
    // Full load is linear between speed nodes, a chord of P/ω: up to ~1e-4 above.
    assert!(
        (m.max_power_w() / 130500.0 - 1.0).abs() < 2e-4,
        "{}",
        m.max_power_w()
    );
    assert!((m.max_torque_nm(20.0).unwrap() - 6525.0).abs() < 1e-9);
    assert!((m.max_torque_nm(500.0).unwrap() / 261.0 - 1.0).abs() < 2e-4);
    assert!(matches!(
        m.fuel_rate_g_s(500.0, 262.0),
        Err(EngineLimit::AboveWot { .. })
    ));
    assert!(matches!(
        m.fuel_rate_g_s(1001.0, 10.0),
        Err(EngineLimit::SpeedAbove { .. })
    ));
}

#[test]
fn bad_values_are_refused_with_their_field() {
    let cases: [(&str, Value, &str); 9] = [
        ("efficiencies", Value::from(vec![0.1; 11]), "efficiencies"),
        ("max_power_w", Value::from(-1.0), "max_power_w"),
        ("max_power_w", Value::from(1e9), "max_power_w"),
        ("max_torque_nm", Value::from(2e4), "max_torque_nm"),
        ("idle_speed_rad_s", Value::from(5.0), "idle_speed_rad_s"),
        ("max_speed_rad_s", Value::from(10.0), "max_speed_rad_s"),
        ("lhv_j_g", Value::from(43.2e6), "lhv_j_g"),
        ("map_step", Value::from(0.0), "map_step"),
        (
            "power_fractions",
            serde_json::json!([0.0, 0.005, 0.015, 0.04, 0.06, 0.1, 0.14, 0.2, 0.4, 0.6, 0.8, 0.9]),
            "power_fractions[11]",
        ),
    ];
    for (field, value, path) in cases {
        let mut v = common::fusion_engine();
        v[field] = value;
        let e = engine(&v).expect_err(field);
        assert!(e.contains(path), "{field}: {e}");
    }
    let mut v = common::fusion_engine();
    v["efficiencies"][7] = Value::from(36.0);
    let e = engine(&v).unwrap_err();
    assert!(e.contains("efficiencies[7]") && e.contains("36"), "{e}");
    let mut v = common::fusion_engine();
    v["efficiencies"][3] = Value::from(0.0);
    assert!(engine(&v).unwrap_err().contains("efficiencies[3]"));
    let mut v = common::fusion_engine();
    v["max_speed_rad_s"] = Value::from(1000.0);
    v["unknown_w"] = Value::from(1.0);
    assert!(engine(&v).unwrap_err().contains("unknown field"));
}

fn motor(v: &Value) -> Result<components::MotorMap, String> {
    let m: Box<dyn components::Motor> =
        serde_json::from_value(v.clone()).map_err(|e| e.to_string())?;
    m.map().map_err(|e| e.to_string())
}

#[test]
fn the_machine_draws_p_over_eta_and_returns_p_times_eta_at_the_curve_nodes() {
    let v = common::prius_motor();
    let m = motor(&v).unwrap();
    let (xs, es) = (curve(&v, "power_fractions"), curve(&v, "efficiencies"));
    for w in [30.0, 120.0, 600.0] {
        for (x, e) in xs.iter().zip(&es).skip(1) {
            let p = x * 53000.0;
            let drawn = m.electrical_power_w(w, p / w).unwrap();
            let back = m.electrical_power_w(w, -p / w).unwrap();
            // Bilinear between grid nodes of step 0.05: within 0.3 % of the loss-free power.
            assert!(
                (drawn * e / p - 1.0).abs() < 3e-3,
                "ω {w}, x {x}: {drawn} W drawn"
            );
            assert!(
                (-back / (p * e) - 1.0).abs() < 3e-3,
                "ω {w}, x {x}: {back} W back"
            );
        }
    }
    // The power limit and the torque limit.
    let (lo, hi) = m.torque_range_nm(500.0).unwrap();
    assert!(
        (hi - 106.0).abs() < 1e-9 && (lo + 106.0).abs() < 1e-9,
        "{lo} {hi}"
    );
    assert_eq!(m.torque_range_nm(10.0).unwrap().1, 2650.0);
}

#[test]
fn bad_machine_values_are_refused_with_their_field() {
    for (field, value) in [
        ("max_power_w", Value::from(0.0)),
        ("max_speed_rad_s", Value::from(1e5)),
        ("rated_voltage_v", Value::from(-1.0)),
        (
            "efficiencies",
            serde_json::json!([0.85, 1.2, 0.87, 0.89, 0.9, 0.91, 0.93, 0.94, 0.94, 0.93, 0.92]),
        ),
    ] {
        let mut v = common::prius_motor();
        v[field] = value;
        let e = motor(&v).expect_err(field);
        assert!(e.contains(field), "{field}: {e}");
    }
}
