//! Battery physics (thesis §2.4): sign convention, efficiency, round trips, limits, §4.3 figures.

mod common;

use approx::{assert_abs_diff_eq, assert_relative_eq};
use components::{Battery, BatteryLimit, BatteryModel};

fn civic() -> BatteryModel {
    let b: Box<dyn Battery> =
        serde_json::from_value(common::preset("civic_ima_mt")["battery"].clone()).unwrap();
    b.model().expect("preset battery is valid")
}

const SOCS: [f64; 5] = [0.3, 0.4, 0.5, 0.6, 0.8];

#[test]
fn efficiency_below_one_charging_above_one_discharging() {
    let b = civic();
    for soc in SOCS {
        assert_eq!(b.efficiency(0.0, soc).unwrap(), 1.0);
        let mut last_chg = 1.0;
        let mut last_dis = 1.0;
        for i in 1..=10 {
            let p = 1000.0 * f64::from(i);
            let chg = b.efficiency(p, soc).unwrap();
            let dis = b.efficiency(-p, soc).unwrap();
            assert!(chg < 1.0 && chg > 0.5, "charging {p} W at {soc}: {chg}");
            assert!(dis > 1.0, "discharging {p} W at {soc}: {dis}");
            // The higher the power, the lower the efficiency (more I²R per watt).
            assert!(chg < last_chg && dis > last_dis, "{p} W at {soc}");
            (last_chg, last_dis) = (chg, dis);
            // Charging stores less than arrives, discharging draws more than leaves.
            assert!(b.internal_from_terminal(p, soc).unwrap() < p);
            assert!(b.internal_from_terminal(-p, soc).unwrap() < -p);
        }
    }
}

#[test]
fn terminal_and_internal_power_invert_each_other() {
    let b = civic();
    for soc in SOCS {
        for i in -20..=20 {
            let p = 500.0 * f64::from(i);
            let internal = b.internal_from_terminal(p, soc).unwrap();
            assert_eq!(internal.signum(), p.signum(), "sign kept at {p} W");
            let back = b.terminal_from_internal(internal, soc).unwrap();
            assert_relative_eq!(back, p, max_relative = 1e-10, epsilon = 1e-9);
            let terminal = b.terminal_from_internal(p, soc).unwrap();
            let back = b.internal_from_terminal(terminal, soc).unwrap();
            assert_relative_eq!(back, p, max_relative = 1e-10, epsilon = 1e-9);
        }
    }
}

#[test]
fn loss_is_i_squared_r() {
    let b = civic();
    let soc = 0.5;
    let v = b.voc_v.eval(soc);
    for (p, r) in [
        (6000.0, b.r_charge_ohm.eval(soc)),
        (-6000.0, b.r_discharge_ohm.eval(soc)),
    ] {
        let internal = b.internal_from_terminal(p, soc).unwrap();
        let current = internal / v;
        assert_relative_eq!(p - internal, r * current * current, max_relative = 1e-9);
    }
}

#[test]
fn civic_preset_matches_thesis_section_4_3() {
    // ±10 kW at the terminals is −12.351 / +8.736 kW internal at SOC 0.5 (SPEC §1).
    let b = civic();
    assert_abs_diff_eq!(
        b.internal_from_terminal(-10_000.0, 0.5).unwrap(),
        -12_351.0,
        epsilon = 2.0
    );
    assert_abs_diff_eq!(
        b.internal_from_terminal(10_000.0, 0.5).unwrap(),
        8_736.0,
        epsilon = 2.0
    );
    let (lo, hi) = b.internal_range_w(0.5).unwrap();
    assert_abs_diff_eq!(lo, -12_351.0, epsilon = 2.0);
    assert_abs_diff_eq!(hi, 8_736.0, epsilon = 2.0);
    assert_relative_eq!(b.energy_capacity_j, 3.1e6);
}

#[test]
fn discharge_beyond_the_discriminant_is_an_error() {
    let b = civic();
    let soc = 0.5;
    let v = b.voc_v.eval(soc);
    let cap = v * v / (4.0 * b.r_discharge_ohm.eval(soc));
    // Exactly at V²/4R the current is V/2R and the internal power −V²/2R.
    let at = b.internal_from_terminal(-cap, soc).unwrap();
    assert_relative_eq!(at, -2.0 * cap, max_relative = 1e-6);
    match b.internal_from_terminal(-cap * 1.01, soc) {
        Err(BatteryLimit::Discriminant {
            requested_w, max_w, ..
        }) => {
            assert_relative_eq!(requested_w, cap * 1.01);
            assert_relative_eq!(max_w, cap);
        }
        other => panic!("expected Discriminant, got {other:?}"),
    }
    let msg = b
        .internal_from_terminal(-cap * 1.01, soc)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("V_oc²/4R") && msg.contains("SOC 0.500"),
        "{msg}"
    );
    // Past the maximum-power point an internal power gives less at the terminals.
    match b.terminal_from_internal(-2.0 * cap * 1.01, soc) {
        Err(BatteryLimit::PastMaxPower { limit_w, .. }) => {
            assert_relative_eq!(limit_w, -2.0 * cap, max_relative = 1e-12)
        }
        other => panic!("expected PastMaxPower, got {other:?}"),
    }
}
