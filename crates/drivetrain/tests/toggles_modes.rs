//! Mode toggles (models VII–XI) and the model table: each switch allows or forbids its mode only.

mod common;

use approx::assert_relative_eq;
use common::toggled::{points, run, same_demands, v};
use drivetrain::{GearMode, Infeasible, Mode, Toggles, UnloadedEngine};
use std::collections::BTreeSet;

/// Field names in which two toggle sets differ.
fn diff(a: &Toggles, b: &Toggles) -> BTreeSet<String> {
    let (a, b) = (
        serde_json::to_value(a).unwrap(),
        serde_json::to_value(b).unwrap(),
    );
    let (a, b) = (a.as_object().unwrap(), b.as_object().unwrap());
    a.keys().filter(|k| a[*k] != b[*k]).cloned().collect()
}

#[test]
fn each_model_differs_from_v_in_its_switches_only() {
    let basic = [
        "battery_efficiency",
        "motor_efficiency",
        "engine_drag",
        "auxiliaries",
        "clutch_slip",
    ];
    let expect: [(&str, &[&str]); 13] = [
        ("I", &basic),
        ("II", &basic[1..]),
        (
            "III",
            &[
                "battery_efficiency",
                "engine_drag",
                "auxiliaries",
                "clutch_slip",
            ],
        ),
        ("IV", &basic[2..]),
        ("IV+drag", &basic[3..]),
        ("IV+drag+aux", &basic[4..]),
        ("V", &[]),
        ("VI", &[&basic[..], &["constant_eta_s"]].concat()),
        ("VII", &["idle_stop", "ber", "charging"]),
        ("VIII", &["ber", "charging"]),
        ("IX", &["charging"]),
        ("X", &["ber"]),
        ("XI", &[]),
    ];
    assert_eq!(
        Toggles::MODELS.to_vec(),
        expect.iter().map(|(n, _)| *n).collect::<Vec<_>>()
    );
    for (name, fields) in expect {
        let t = Toggles::model(name).unwrap();
        let want: BTreeSet<String> = fields.iter().map(|s| s.to_string()).collect();
        assert_eq!(diff(&t, &v()), want, "model {name}");
        assert_eq!(Toggles::model(&name.to_lowercase()), Some(t));
    }
    assert_eq!(Toggles::model("VI").unwrap().constant_eta_s, Some(1.0));
    assert_eq!(Toggles::default(), v());
    assert_eq!(Toggles::model("XII"), None);
}

#[test]
fn ber() {
    let car = common::car("civic_ima_mt");
    let off = Toggles { ber: false, ..v() };
    let (a, b) = (run(&car, &v(), 0.0), run(&car, &off, 0.0));
    assert!(b.iter().all(|(d, _)| d.drive_w >= 0.0));
    assert!(a.iter().any(|(d, _)| d.drive_w < -1000.0));
    // Without BER the whole braking power goes to the friction brakes.
    for ((don, _), (doff, _)) in a.iter().zip(&b) {
        assert_eq!(don.wheel_w, doff.wheel_w);
        if doff.braking && doff.clutch != drivetrain::ClutchState::Open {
            assert_relative_eq!(doff.wheel_brake_w, -doff.wheel_w, max_relative = 1e-12);
            assert_relative_eq!(
                don.wheel_brake_w,
                -don.wheel_w * (1.0 - car.body().ber_fraction),
                max_relative = 1e-9
            );
        }
    }
    // A conventional car has no BER to switch off.
    let conv = common::car("jazz_1.4_mt");
    same_demands(&run(&conv, &v(), 0.0), &run(&conv, &off, 0.0), &[]);
}

#[test]
fn charging() {
    let car = common::car("civic_ima_mt");
    let off = Toggles {
        charging: false,
        ..v()
    };
    let (a, b) = (run(&car, &v(), 2000.0), run(&car, &off, 2000.0));
    same_demands(&a, &b, &[]);
    let (mut refused, mut ber_kept) = (0, 0);
    for ((_, pon), (_, poff)) in a.iter().zip(&b) {
        let Ok(p) = pon else { continue };
        if p.engine_w > 0.0 && p.battery_terminal_w > 0.0 {
            assert!(
                matches!(poff, Err(Infeasible::ChargingDisabled { .. })),
                "step {}",
                p.k
            );
            refused += 1;
        } else if p.engine_w == 0.0 {
            assert_eq!(
                poff.as_ref().ok(),
                Some(p),
                "step {}: braking may still charge",
                p.k
            );
            ber_kept += 1;
        }
    }
    assert!(refused > 500 && ber_kept > 50, "{refused} {ber_kept}");
    // Discharging is untouched.
    assert_eq!(
        points(&run(&car, &v(), -3000.0)),
        points(&run(&car, &off, -3000.0))
    );
}

#[test]
fn idle_stop() {
    let car = common::car("civic_ima_mt");
    let batt = car.battery().unwrap();
    let nedc = common::nedc(&car);
    let off = Toggles {
        idle_stop: false,
        ..v()
    };
    // With the engine off the battery alone feeds the auxiliaries.
    let ps = batt
        .internal_from_terminal(-car.body().aux_power_w, batt.soc_initial)
        .unwrap();
    let (lv, loff) = (
        car.layout(&v(), GearMode::Cycle),
        car.layout(&off, GearMode::Cycle),
    );
    let soc = batt.soc_initial;
    let mut stops = 0;
    for k in (0..nedc.n_steps()).filter(|k| nedc.step(*k).is_standstill()) {
        assert!(matches!(
            loff.step(&nedc, k).at(ps, false, soc),
            Err(Infeasible::EngineOffNotAllowed { .. })
        ));
        let p = lv.step(&nedc, k).at(ps, false, soc).unwrap();
        assert_eq!((p.mode, p.fuel_g_s, p.engine_on), (Mode::IS, 0.0, false));
        assert!(
            lv.step(&nedc, k).at(0.0, false, soc).is_err(),
            "aux needs the battery"
        );
        stops += 1;
    }
    assert!(stops > 250, "{stops}");
}

#[test]
fn engine_off_unloaded_and_unloaded_engine_fuel() {
    let car = common::car("civic_ima_mt");
    let nedc = common::nedc(&car);
    let on = Toggles {
        engine_off_unloaded: true,
        ..v()
    };
    let map_fuel = Toggles {
        unloaded_engine: UnloadedEngine::MapAtZeroTorque,
        ..v()
    };
    let soc = car.battery().unwrap().soc_initial;
    let (lv, lon, lmap) = (
        car.layout(&v(), GearMode::Cycle),
        car.layout(&on, GearMode::Cycle),
        car.layout(&map_fuel, GearMode::Cycle),
    );
    let (mut off_ok, mut idling) = (0, 0);
    for k in 0..nedc.n_steps() {
        let step = nedc.step(k);
        if step.is_standstill() {
            continue;
        }
        let sv = lv.step(&nedc, k);
        let d = sv.view().unwrap();
        assert!(matches!(
            sv.at(0.0, false, soc),
            Err(Infeasible::EngineOffNotAllowed { .. })
        ));
        if d.braking {
            if let Ok(p) = lon.step(&nedc, k).at(0.0, false, soc) {
                assert_eq!(p.fuel_g_s, 0.0);
                off_ok += 1;
            }
        }
        if let (Ok(p), Ok(q)) = (
            sv.at(0.0, true, soc),
            lmap.step(&nedc, k).at(0.0, true, soc),
        ) {
            if p.engine_w == 0.0 {
                assert_eq!(p.fuel_g_s, car.engine().idle_fuel_g_s);
                let w = d.shaft_speed_rad_s;
                assert_eq!(q.fuel_g_s, car.engine().fuel_rate_g_s(w, 0.0).unwrap());
                if w > 1.5 * car.engine().idle_speed_rad_s {
                    assert!(q.fuel_g_s > p.fuel_g_s, "step {k}: more fuel at speed");
                }
                idling += 1;
            }
        }
    }
    assert!(off_ok > 50 && idling > 50, "{off_ok} {idling}");
}
