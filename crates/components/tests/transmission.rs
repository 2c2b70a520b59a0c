//! Transmissions and clutch: losses positive in both flow directions, ideal when switched off.

mod common;

use approx::assert_relative_eq;
use components::{Clutch, Ratios, Transmission};

fn trans(preset: &str) -> Box<dyn Transmission> {
    let t: Box<dyn Transmission> =
        serde_json::from_value(common::preset(preset)["transmission"].clone()).unwrap();
    t.validate().expect("preset transmission is valid");
    t
}

fn check_losses(t: &dyn Transmission, ratio: f64) {
    for w_in in [50.0, 150.0, 300.0, 600.0] {
        for p in [200.0, 2_000.0, 20_000.0] {
            let drive = t.input_power_w(p, w_in, ratio);
            assert!(drive > p, "driving {p} W at {w_in} rad/s: input {drive}");
            let brake = t.input_power_w(-p, w_in, ratio);
            assert!(
                brake > -p,
                "braking {p} W: loss must be positive, input {brake}"
            );
        }
        // Hard braking: less arrives at the input than left the wheels.
        let brake = t.input_power_w(-20_000.0, w_in, ratio);
        assert!(brake < 0.0 && brake.abs() < 20_000.0, "{brake}");
    }
}

#[test]
fn manual_losses_are_the_constant_efficiencies_in_the_flow_direction() {
    let t = trans("civic_ima_mt");
    let Ratios::Discrete(gears) = t.ratios() else {
        panic!("manual has gears")
    };
    assert_eq!(gears.len(), 5);
    for g in &gears {
        check_losses(t.as_ref(), *g);
    }
    let eta = 0.95 * 0.98;
    assert_relative_eq!(t.input_power_w(1000.0, 100.0, gears[0]), 1000.0 / eta);
    assert_relative_eq!(t.input_power_w(-1000.0, 100.0, gears[0]), -1000.0 * eta);
    assert_eq!(t.input_inertia_kg_m2(gears[0]), 0.0);
}

#[test]
fn cvt_losses_are_positive_and_grow_with_speed() {
    let t = trans("civic_ima_cvt");
    let Ratios::Continuous { min, max } = t.ratios() else {
        panic!("CVT has a ratio range")
    };
    assert!(min < max);
    for r in [min, 1.0, max] {
        check_losses(t.as_ref(), r);
    }
    // The pump costs power whatever the load, more at higher speed.
    let idle = t.input_power_w(0.0, 100.0, 1.0);
    assert!(idle > 0.0);
    assert!(t.input_power_w(0.0, 300.0, 1.0) > idle);
    // Poor efficiency at low torque, better at high.
    let eff = |p: f64| p / t.input_power_w(p, 200.0, 1.0);
    assert!(eff(500.0) < eff(20_000.0));
    // Secondary pulley inertia reflects through the ratio (G.13).
    assert!(t.input_inertia_kg_m2(min) > t.input_inertia_kg_m2(max));
}

#[test]
fn clutch_slip_loss_is_speed_difference_times_torque() {
    let c: Box<dyn Clutch> =
        serde_json::from_value(common::preset("civic_ima_mt")["clutch"].clone()).unwrap();
    c.validate().unwrap();
    assert_relative_eq!(c.engage_wheel_speed_rad_s(), 6.02);
    assert_relative_eq!(c.slip_loss_w(84.0, 50.0, 20.0), 34.0 * 20.0);
    assert_eq!(c.slip_loss_w(84.0, 84.0, 20.0), 0.0);
    assert!(c.slip_loss_w(50.0, 84.0, 20.0) >= 0.0);
    let bad: Box<dyn Clutch> =
        serde_json::from_str(r#"{"type": "friction_clutch", "engage_wheel_speed_rad_s": -1}"#)
            .unwrap();
    assert_eq!(bad.validate().unwrap_err().path, "engage_wheel_speed_rad_s");
}
