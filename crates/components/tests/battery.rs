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

/// A consistency check, not a validation: the preset's resistances were set so that ±10 kW
/// at the terminals gives the thesis's −12.351 / +8.736 kW internal at SOC 0.5 (SPEC §1);
/// this checks the battery model still reproduces the figures it was set from. The
/// validation against measured data is [`preset_battery_against_nrels_insight_pack`].
#[test]
fn civic_preset_reproduces_the_internal_powers_it_was_set_from() {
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

/// Internal power (W, < 0 discharging) of a V_oc–R cell at terminal power `p` (> 0 charging).
fn internal_by_hand(voc: f64, r: f64, p: f64) -> f64 {
    if p >= 0.0 {
        // p = V i + R i², the current i into the store.
        voc * (-voc + (voc * voc + 4.0 * r * p).sqrt()) / (2.0 * r)
    } else {
        // −p = V i − R i², the current i out of the store.
        -voc * (voc - (voc * voc + 4.0 * r * p).sqrt()) / (2.0 * r)
    }
}

/// A validation: NREL measured the Honda Insight's pack (ADVISOR's ESS_NIMH6, 20 modules of
/// 6 Panasonic cells, 25 °C), the same 120-cell, 144 V NiMH technology as the Civic IMA's
/// and a source the thesis names for its figure 2.11; nothing in the preset was set from
/// this file. Inside the SOC window the open-circuit voltage agrees within 3 % (the preset's
/// curve was read off a plotted figure; measured at most 2.6 %), and so does the internal
/// power of charging at 10 kW within 1 % (measured within 0.4 %: the charge resistances
/// agree within 9 %, and the I²R loss is an eighth of the power). Discharging does not agree:
/// NREL's discharge resistance is 25–32 % above the preset's, so 10 kW out of the Insight's
/// pack takes 15.2–17.2 kW from the store against the preset's 12.3–12.7 kW (19–26 % more).
/// That difference is printed, not asserted, and named in README.md ("Data").
#[test]
fn preset_battery_against_nrels_insight_pack() {
    let Some(path) = test_support::shared("data/advisor/ESS_NIMH6.json") else {
        return;
    };
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let n = v["modules_in_insight_pack"].as_f64().unwrap();
    let row = |key: &str| -> Vec<f64> {
        // Rows are temperatures (0 °C a copy of 25 °C); the last is the measured one.
        let rows = v[key]["values"].as_array().unwrap();
        serde_json::from_value(rows.last().unwrap().clone()).unwrap()
    };
    let socs: Vec<f64> = serde_json::from_value(v["soc_breakpoints"]["values"].clone()).unwrap();
    let (voc, r_dis, r_chg) = (row("voc"), row("r_dis"), row("r_chg"));
    let b = civic();
    let mut worst_voc: f64 = 0.0;
    for (i, &soc) in socs.iter().enumerate() {
        if !(b.soc_min - 1e-9..=b.soc_max + 1e-9).contains(&soc) {
            continue;
        }
        let (pack_voc, pack_chg, pack_dis) = (n * voc[i], n * r_chg[i], n * r_dis[i]);
        let dv = b.voc_v.eval(soc) / pack_voc - 1.0;
        worst_voc = worst_voc.max(dv.abs());
        assert!(dv.abs() < 0.03, "V_oc at SOC {soc}: {:+.1} %", dv * 100.0);
        let ours_chg = b.internal_from_terminal(10_000.0, soc).unwrap();
        let nrel_chg = internal_by_hand(pack_voc, pack_chg, 10_000.0);
        // The hand formula is the preset's own model: it reproduces it exactly.
        let same = internal_by_hand(b.voc_v.eval(soc), b.r_charge_ohm.eval(soc), 10_000.0);
        approx::assert_relative_eq!(same, ours_chg, max_relative = 1e-9);
        assert_relative_eq!(ours_chg, nrel_chg, max_relative = 0.01);
        let ours_dis = b.internal_from_terminal(-10_000.0, soc).unwrap();
        let nrel_dis = internal_by_hand(pack_voc, pack_dis, -10_000.0);
        eprintln!(
            "SOC {soc:.1}: V_oc {:+.1} %; +10 kW stores {ours_chg:.0} W (NREL's pack {nrel_chg:.0} W); −10 kW takes {:.0} W (NREL's pack {:.0} W, {:+.0} %)",
            dv * 100.0,
            -ours_dis,
            -nrel_dis,
            (ours_dis / nrel_dis - 1.0) * 100.0
        );
    }
    assert!(worst_voc > 0.0, "the SOC window holds breakpoints");
}

/// FASTSim's battery: one efficiency each way at every power and SOC, round trips exact, the
/// cells' own limit unbounded (only the declared power limits bind), bad fields named.
#[test]
fn a_constant_efficiency_battery_stores_eta_p_and_draws_p_over_eta() {
    let b: Box<dyn Battery> = serde_json::from_value(common::prius_battery()).unwrap();
    let m = b.model().unwrap();
    let eta = 0.9848857801796105;
    for soc in [0.25, 0.5, 0.95] {
        for p in [-50_000.0, -700.0, 0.0, 300.0, 20_000.0] {
            let internal = m.internal_from_terminal(p, soc).unwrap();
            let want = if p >= 0.0 { p * eta } else { p / eta };
            assert_relative_eq!(internal, want, max_relative = 1e-15);
            assert_relative_eq!(
                m.terminal_from_internal(internal, soc).unwrap(),
                p,
                max_relative = 1e-12
            );
            assert_eq!(
                m.at_soc(soc).internal_from_terminal(p).unwrap(),
                internal,
                "at_soc is the model bit for bit"
            );
        }
        assert_eq!(m.most_discharge_w(soc), f64::INFINITY);
        let (lo, hi) = m.internal_range_w(soc).unwrap();
        assert_relative_eq!(lo, -1e6 / eta, max_relative = 1e-15);
        assert_relative_eq!(hi, 1e6 * eta, max_relative = 1e-15);
    }
    for (field, value, says) in [
        ("efficiency", 98.5, "efficiency must be in (0, 1]"),
        ("efficiency", 0.3, "plausible range [0.5, 1]"),
        ("soc_initial", 0.1, "must be in [0.25, 0.95]"),
        (
            "energy_capacity_j",
            2.7,
            "plausible range [1000, 10000000000] J",
        ),
    ] {
        let mut v = common::prius_battery();
        v[field] = serde_json::json!(value);
        let b: Box<dyn Battery> = serde_json::from_value(v).unwrap();
        let e = b.validate().unwrap_err().to_string();
        assert!(e.starts_with(field) && e.contains(says), "{field}: {e}");
    }
    let mut v = common::prius_battery();
    v["capacity_ah"] = serde_json::json!(6.5);
    let e = serde_json::from_value::<Box<dyn Battery>>(v).unwrap_err();
    assert!(e.to_string().contains("capacity_ah"), "{e}");
}
