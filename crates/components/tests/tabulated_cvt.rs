//! The tabulated CVT: a hand-computed point of the shipped Subaru map, a constant map against
//! constant efficiency, losses positive both ways, and the errors and warnings of bad maps.

mod common;

use approx::assert_relative_eq;
use common::advisor;
use components::{Cvt, Transmission};
use serde_json::{json, Value};

fn parse(v: Value) -> Box<dyn Transmission> {
    serde_json::from_value(v).expect("parses")
}

fn subaru() -> Box<dyn Transmission> {
    let t = parse(advisor::shipped("TX_CVT50_SUBARU"));
    t.validate().expect("the shipped map is valid");
    t
}

/// Two ratios, two speeds, three torques, one efficiency everywhere.
fn constant(eta: f64) -> Value {
    let row = vec![eta; 3];
    json!({
        "type": "tabulated_cvt",
        "ratio_min": 0.5, "ratio_max": 2.0,
        "final_drive_ratio": 4.0, "final_drive_efficiency": 1.0,
        "primary_inertia_kg_m2": 0.01, "secondary_inertia_kg_m2": 0.014,
        "ratio_breakpoints": [0.5, 2.0],
        "input_speed_breakpoints_rad_s": [100.0, 400.0],
        "input_torque_breakpoints_nm": [10.0, 50.0, 100.0],
        "efficiency_map": [[row.clone(), row.clone()], [row.clone(), row]],
    })
}

#[test]
fn subaru_map_reproduces_a_hand_computed_point() {
    let t = subaru();
    // Ratio 0.75 is halfway between the maps of pulley ratios 0.5 and 1 (ADVISOR's 2.915 and
    // 5.83 overall), 1750 rpm halfway between the rows of 1500 and 2000 rpm, whose entries are
    // equal in both maps. At the torque breakpoints 20 and 30 lbf·ft (27.11 and 40.67 N·m):
    // η = (0.9097 + 0.9169) / 2 = 0.9133 and (0.9471 + 0.9227) / 2 = 0.9349.
    let w = 1750.0 * std::f64::consts::PI / 30.0;
    let (t1, t2) = (20.0 * 4.448 / 3.281, 30.0 * 4.448 / 3.281);
    let t_in = 0.5 * (t1 + t2);
    let t_out = 0.5 * (t1 * 0.9133 + t2 * 0.9349);
    assert_relative_eq!(
        t.input_power_w(t_out * w, w, 0.75),
        t_in * w,
        max_relative = 1e-12
    );
    // Braking through the same cell: the input gets T of T/η from the wheels.
    let back = 0.5 * (t1 / 0.9133 + t2 / 0.9349);
    assert_relative_eq!(
        t.input_power_w(-back * w, w, 0.75),
        -t_in * w,
        max_relative = 1e-12
    );
}

#[test]
fn a_constant_map_is_a_constant_efficiency() {
    let eta = 0.9;
    let t = parse(constant(eta));
    t.validate().unwrap();
    // The assumed CVT without pump loss and with k = 1 − η loses the same driving.
    let assumed: Cvt = serde_json::from_value(json!({
        "ratio_min": 0.5, "ratio_max": 2.0, "final_drive_ratio": 4.0,
        "final_drive_efficiency": 1.0, "primary_inertia_kg_m2": 0.01,
        "secondary_inertia_kg_m2": 0.014, "pump_loss_torque_nm": 0.0,
        "pump_loss_torque_nm_per_rad_s": 0.0, "mechanical_loss_fraction": 1.0 - eta,
    }))
    .unwrap();
    // Inside the grid, between ratios and speeds and beyond them, above the largest torque.
    for w in [50.0, 100.0, 250.0, 400.0, 700.0] {
        for r in [0.3, 0.5, 1.2, 2.0, 3.0] {
            for t_in in [10.0, 30.0, 77.0, 100.0, 400.0] {
                let p_out = t_in * eta * w;
                assert_relative_eq!(t.input_power_w(p_out, w, r), t_in * w, max_relative = 1e-12);
                assert_relative_eq!(
                    t.input_power_w(p_out, w, r),
                    assumed.input_power_w(p_out, w, r),
                    max_relative = 1e-12
                );
                let p_back = t_in / eta * w;
                assert_relative_eq!(
                    t.input_power_w(-p_back, w, r),
                    -t_in * w,
                    max_relative = 1e-12
                );
            }
        }
        assert_relative_eq!(t.input_inertia_kg_m2(0.5), assumed.input_inertia_kg_m2(0.5));
    }
    // Standstill: the limit of unbounded torque, the efficiency itself.
    assert_relative_eq!(
        t.input_power_w(900.0, 0.0, 1.0),
        1000.0,
        max_relative = 1e-12
    );
}

#[test]
fn measured_losses_are_positive_both_ways_and_at_zero_load() {
    let t = subaru();
    for r in [0.4, 0.5, 0.8, 1.7, 2.5, 2.6] {
        for w in [60.0, 157.0, 300.0, 523.6, 700.0] {
            // Zero load still costs torque: the output side of ±T_0 is crossed straight.
            assert!(t.input_power_w(0.0, w, r) > 0.0);
            for p in [200.0, 2_000.0, 20_000.0, 60_000.0] {
                // The loss: under 30 % of the power, plus at most the first breakpoint's
                // torque where the zero crossing dominates at light load.
                let drive = t.input_power_w(p, w, r);
                let bound = p / 0.7 + 13.6 * w;
                assert!(
                    drive > p && drive < bound,
                    "{p} W at {w} rad/s, ratio {r}: {drive}"
                );
                // Braking gently, the zero-load loss can exceed what the wheels give.
                let brake = t.input_power_w(-p, w, r);
                assert!(
                    brake > -p && (p < 20_000.0 || brake < 0.0),
                    "{p} W back: {brake}"
                );
            }
            // More power in for more power out: the map inverts to one torque.
            let mut last = f64::NEG_INFINITY;
            for k in -100..=100 {
                let p = f64::from(k) * 300.0;
                let p_in = t.input_power_w(p, w, r);
                assert!(p_in > last, "input power falls at {p} W");
                last = p_in;
            }
        }
    }
}

fn error_of(v: Value) -> components::FieldError {
    parse(v).validate().expect_err("invalid")
}

#[test]
fn bad_maps_name_the_field_and_the_limit() {
    let mut v = constant(0.9);
    v["efficiency_map"][1][0][2] = json!(1.2);
    let e = error_of(v);
    assert_eq!(e.path, "efficiency_map[1][0][2]");
    assert!(e.rule.contains("(0, 1]"), "{e}");

    let mut v = constant(0.9);
    v["efficiency_map"][0][1][1] = json!(0.05);
    let e = error_of(v);
    assert_eq!(e.path, "efficiency_map[0][1][1]");
    assert!(e.rule.contains("plausible range [0.2, 1]"), "{e}");

    // At 100 N·m, 0.3 carries less than 50 N·m at 0.9 does.
    let mut v = constant(0.9);
    v["efficiency_map"][0][0][2] = json!(0.3);
    let e = error_of(v);
    assert_eq!(e.path, "efficiency_map[0][0][2]");
    assert!(e.rule.contains("must rise with input torque"), "{e}");

    let mut v = constant(0.9);
    v["efficiency_map"][1] = json!([[0.9, 0.9, 0.9]]);
    let e = error_of(v);
    assert_eq!(e.path, "efficiency_map[1]");
    assert!(e.rule.contains("input speed breakpoint (2)"), "{e}");

    let mut v = constant(0.9);
    v["efficiency_map"][0][0] = json!([0.9, 0.9]);
    assert_eq!(error_of(v).path, "efficiency_map[0][0]");

    let mut v = constant(0.9);
    v["ratio_breakpoints"] = json!([2.0, 0.5]);
    assert_eq!(error_of(v).path, "ratio_breakpoints[1]");

    let mut v = constant(0.9);
    v["input_torque_breakpoints_nm"] = json!([0.0, 50.0, 100.0]);
    assert_eq!(error_of(v).path, "input_torque_breakpoints_nm[0]");

    let mut v = constant(0.9);
    v["input_speed_breakpoints_rad_s"] = json!([100.0, 1e6]);
    let e = error_of(v);
    assert_eq!(e.path, "input_speed_breakpoints_rad_s[1]");
    assert!(e.rule.contains("2000"), "{e}");

    let mut v = constant(0.9);
    v["ratio_max"] = json!(0.4);
    assert_eq!(error_of(v).path, "ratio_max");

    let mut v = constant(0.9);
    v["final_drive_efficiency"] = json!(0.0);
    assert_eq!(error_of(v).path, "final_drive_efficiency");

    let mut v = constant(0.9);
    v["efficiency_map"] = json!([]);
    assert_eq!(error_of(v).path, "efficiency_map");

    let mut v = constant(0.9);
    v["efficiency_maps"] = json!([]);
    let err = serde_json::from_value::<Box<dyn Transmission>>(v).unwrap_err();
    assert!(err.to_string().contains("efficiency_maps"), "{err}");
}

#[test]
fn odd_maps_warn() {
    assert!(
        subaru().warnings().is_empty(),
        "the shipped map is plausible"
    );
    let mut v = constant(0.99);
    v["ratio_min"] = json!(0.4);
    let w = parse(v).warnings();
    assert!(
        w.iter()
            .any(|w| w.path == "ratio_min" && w.message.contains("beyond the map")),
        "{w:?}"
    );
    assert!(
        w.iter()
            .any(|w| w.path == "efficiency_map" && w.message.contains("0.990")),
        "{w:?}"
    );
    let w = parse(constant(0.3)).warnings();
    assert!(
        w.iter()
            .any(|w| w.message.contains("lowest efficiency 0.300")),
        "{w:?}"
    );
}
