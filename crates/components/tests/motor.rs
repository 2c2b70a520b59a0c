//! Motor maps: efficiency bounds inside the limits, the electrical ↔ torque inversion, ADVISOR data.

mod common;

use approx::assert_relative_eq;
use common::advisor;
use components::{Motor, MotorLimit, MotorMap};
use serde_json::Value;

fn map_of(v: Value) -> MotorMap {
    let m: Box<dyn Motor> = serde_json::from_value(v).expect("motor parses");
    m.map().expect("motor is valid")
}

fn civic() -> MotorMap {
    map_of(common::preset("civic_ima_mt")["motor"].clone())
}

fn advisor_motor() -> MotorMap {
    map_of(advisor::insight_motor())
}

/// (speed, torque) on a grid covering the whole allowed range, zero torque and speed left out.
fn grid(m: &MotorMap) -> Vec<(f64, f64)> {
    let mut pts = Vec::new();
    for i in 1..=24 {
        let w = m.max_speed_rad_s() * f64::from(i) / 24.0;
        let (lo, hi) = m.torque_range_nm(w).unwrap();
        for j in 1..=16 {
            let f = f64::from(j) / 16.0;
            pts.push((w, hi * f));
            pts.push((w, lo * f));
        }
    }
    pts
}

#[test]
fn tabulated_motor_efficiency_is_in_zero_one_everywhere() {
    for m in [advisor_motor(), map_of(common::small_motor())] {
        for (w, t) in grid(&m) {
            let eta = m.efficiency(w, t).unwrap();
            assert!(eta > 0.0 && eta <= 1.0, "{eta} at {w} rad/s, {t} N·m");
            let pe = m.electrical_power_w(w, t).unwrap();
            assert!(pe > w * t, "losses are positive at {w}, {t}");
            assert_eq!(m.check_torque(w, t).unwrap(), t);
        }
        assert_eq!(m.efficiency(100.0, 0.0).unwrap(), 1.0);
    }
}

#[test]
fn loss_model_motor_efficiency_bounds() {
    let m = civic();
    let mut generating_positive = 0;
    for (w, t) in grid(&m) {
        let eta = m.efficiency(w, t).unwrap();
        let pe = m.electrical_power_w(w, t).unwrap();
        assert!(pe > w * t, "losses are positive at {w}, {t}");
        if t > 0.0 {
            assert!(eta > 0.0 && eta < 1.0, "motoring {eta} at {w}, {t}");
        } else if pe < 0.0 {
            // Generating returns power whenever losses stay below the mechanical input.
            assert!(eta > 0.0 && eta < 1.0, "generating {eta} at {w}, {t}");
            generating_positive += 1;
        } else {
            // Losses above the mechanical input: nothing comes back.
            assert_eq!(eta, 0.0);
        }
    }
    assert!(generating_positive > 100);
}

#[test]
fn limits_are_errors() {
    let m = civic();
    let w = 200.0;
    let (lo, hi) = m.torque_range_nm(w).unwrap();
    assert_relative_eq!(hi, (10_000.0 / w).min(m.max_torque_nm.eval(w)));
    assert_relative_eq!(lo, -hi);
    assert!(matches!(
        m.electrical_power_w(w, hi + 1.0),
        Err(MotorLimit::TorqueAbove { .. })
    ));
    assert!(matches!(
        m.electrical_power_w(w, lo - 1.0),
        Err(MotorLimit::TorqueBelow { .. })
    ));
    assert!(matches!(
        m.torque_range_nm(m.max_speed_rad_s() + 1.0),
        Err(MotorLimit::SpeedAbove { .. })
    ));
    // Power limit: above the corner speed the torque limit is P/ω.
    let (_, hi_fast) = m.torque_range_nm(500.0).unwrap();
    assert_relative_eq!(hi_fast * 500.0, 10_000.0, max_relative = 1e-12);
}

#[test]
fn torque_for_electrical_inverts_electrical_w() {
    for m in [civic(), advisor_motor()] {
        for i in 1..=12 {
            let w = m.max_speed_rad_s() * f64::from(i) / 13.0;
            let at = m.at_speed(w).unwrap();
            let (lo, hi) = at.torque_range_nm();
            let p0 = at.electrical_w(0.0);
            assert_eq!(at.torque_for_electrical(p0).unwrap(), 0.0);
            for j in -40..=40 {
                let t = if j < 0 { lo } else { hi } * (f64::from(j).abs() / 40.0);
                let p = at.electrical_w(t);
                // The map's own electrical power at that torque (bilinear loss).
                assert_relative_eq!(
                    p,
                    m.electrical_power_w(w, t).unwrap(),
                    max_relative = 1e-9,
                    epsilon = 1e-6
                );
                let back = at.torque_for_electrical(p).unwrap();
                // Electrical power always maps back onto itself ...
                assert_relative_eq!(
                    at.electrical_w(back),
                    p,
                    max_relative = 1e-9,
                    epsilon = 1e-6
                );
                // ... and to the same torque on the branch the search prefers.
                if (t > 0.0 && p >= p0) || (t < 0.0 && p < p0 && p < 0.0) {
                    assert_relative_eq!(back, t, max_relative = 1e-9, epsilon = 1e-9);
                }
            }
            let (pmin, pmax) = at.electrical_range_w();
            assert!(matches!(
                at.torque_for_electrical(pmax + 1.0),
                Err(MotorLimit::ElectricalPower { .. })
            ));
            assert!(at.torque_for_electrical(pmin - 1.0).is_err());
        }
    }
}

#[test]
fn advisor_motor_map_is_exact_on_breakpoints_and_linear_between() {
    let mc = advisor::insight_motor();
    let m = advisor_motor();
    let ws = advisor::nums(&mc, "speed_breakpoints_rad_s");
    let ts = advisor::nums(&mc, "torque_breakpoints_nm");
    let eff = advisor::table(&mc, "efficiency_map");
    let loss = |i: usize, j: usize| {
        let pm = (ws[i] * ts[j]).abs();
        if ts[j] > 0.0 {
            pm * (1.0 / eff[i][j] - 1.0)
        } else {
            pm * (1.0 - eff[i][j])
        }
    };
    let mut checked = 0;
    for i in 1..ws.len() {
        let (lo, hi) = m.torque_range_nm(ws[i]).unwrap();
        for j in 0..ts.len() {
            if ts[j] < lo || ts[j] > hi || ts[j] == 0.0 {
                continue;
            }
            // η at a breakpoint is the file's value.
            assert_relative_eq!(
                m.efficiency(ws[i], ts[j]).unwrap(),
                eff[i][j],
                max_relative = 1e-12
            );
            checked += 1;
            // Loss power is linear between torque breakpoints.
            if j + 1 < ts.len() && ts[j + 1] <= hi && ts[j] * ts[j + 1] >= 0.0 {
                let tm = 0.5 * (ts[j] + ts[j + 1]);
                let got = m.electrical_power_w(ws[i], tm).unwrap() - ws[i] * tm;
                assert_relative_eq!(
                    got,
                    0.5 * (loss(i, j) + loss(i, j + 1)),
                    max_relative = 1e-9
                );
            }
        }
    }
    assert!(checked > 100, "{checked}");
    assert_relative_eq!(m.inertia_kg_m2, mc["inertia_kg_m2"].as_f64().unwrap());
    let gen = advisor::nums(&mc, "max_generating_torque_nm");
    assert_relative_eq!(m.max_generating_torque_nm.eval(ws[5]), gen[5]);
}
