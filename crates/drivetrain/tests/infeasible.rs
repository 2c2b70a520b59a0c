//! Each infeasibility names its limit: overspeed, WOT, motor and battery limits, neutral, no gear.

mod common;

use approx::assert_relative_eq;
use components::{BatteryLimit, EngineLimit, MotorLimit};
use cycles::Step;
use drivetrain::{Infeasible, PointError, Powertrain, StepError, Toggles};

fn v() -> Toggles {
    Toggles::model("V").unwrap()
}

fn steady(k: usize, speed_m_s: f64, accel_m_s2: f64, gear: u8) -> Step {
    Step {
        k,
        speed_m_s,
        accel_m_s2,
        v_start_m_s: speed_m_s - 0.5 * accel_m_s2,
        v_end_m_s: speed_m_s + 0.5 * accel_m_s2,
        grade: 0.0,
        gear: Some(gear),
        distance_m: speed_m_s,
    }
}

fn rpm(w: f64) -> String {
    format!("{:.0} rpm", w * 30.0 / std::f64::consts::PI)
}

#[test]
fn overspeed_names_step_gear_and_rpm() {
    let car = common::car("civic_ima_mt");
    let nedc = common::nedc(&car);
    let k = (0..nedc.n_steps())
        .max_by(|a, b| nedc.step(*a).speed_m_s.total_cmp(&nedc.step(*b).speed_m_s))
        .unwrap();
    let err = car
        .demand(&nedc.step(k), Some((1, car.gear_ratio(1).unwrap())), &v())
        .unwrap_err();
    let StepError::Overspeed {
        k: at,
        gear,
        speed_rad_s,
        max_rad_s,
    } = err.clone()
    else {
        panic!("expected Overspeed, got {err:?}")
    };
    assert_eq!((at, gear), (k, 1));
    assert_relative_eq!(max_rad_s, car.engine.max_speed_rad_s());
    assert!(speed_rad_s > max_rad_s);
    let msg = err.to_string();
    assert!(
        msg.starts_with(&format!("t = {k} s: gear 1 needs ")),
        "{msg}"
    );
    assert!(
        msg.contains(&rpm(speed_rad_s)) && msg.contains(&rpm(max_rad_s)),
        "{msg}"
    );
}

#[test]
fn wot_exceeded_names_torque_and_wot() {
    let car = common::car("civic_ima_mt");
    let step = steady(42, 12.0, 1.5, 5);
    let d = car
        .demand(&step, Some((5, car.gear_ratio(5).unwrap())), &v())
        .unwrap();
    let err = car.evaluate(&d, 0.0, true, &v()).unwrap_err();
    let Infeasible::Engine {
        k,
        limit:
            EngineLimit::AboveWot {
                torque_nm,
                wot_nm,
                speed_rad_s,
            },
    } = err
    else {
        panic!("expected AboveWot, got {err:?}")
    };
    assert_eq!(k, 42);
    assert_relative_eq!(speed_rad_s, d.shaft_speed_rad_s);
    assert_relative_eq!(wot_nm, car.engine.max_torque_nm(speed_rad_s).unwrap());
    assert!(torque_nm > wot_nm);
    let msg = err.to_string();
    assert!(msg.contains(&format!("{torque_nm:.1} N·m")), "{msg}");
    assert!(msg.contains(&format!("WOT {wot_nm:.1} N·m")), "{msg}");
    // First gear spins the engine fast enough to deliver it.
    let d1 = car
        .demand(&step, Some((1, car.gear_ratio(1).unwrap())), &v())
        .unwrap();
    assert!(car.evaluate(&d1, 0.0, true, &v()).is_ok());
}

#[test]
fn motor_only_cannot_exceed_the_motor_or_battery() {
    let car = common::car("civic_ima_mt");
    let t = Toggles {
        engine_off_unloaded: true,
        ..v()
    };
    let d = car
        .demand(
            &steady(7, 16.0, 0.8, 3),
            Some((3, car.gear_ratio(3).unwrap())),
            &t,
        )
        .unwrap();
    assert!(d.shaft_demand_w > 20_000.0, "{}", d.shaft_demand_w);
    let batt = car.battery.as_ref().unwrap();
    for i in 0..=80 {
        let ps = -500.0 * f64::from(i);
        let err = car
            .evaluate(&d, ps, false, &t)
            .expect_err("20 kW motor-only");
        assert!(
            matches!(
                err,
                Infeasible::EngineOffShort { .. }
                    | Infeasible::BatteryPower { .. }
                    | Infeasible::Battery { .. }
                    | Infeasible::Motor { .. }
            ),
            "{ps} W: {err:?}"
        );
    }
    // At the battery's terminal limit the motor converts it all and still falls short.
    let full = batt
        .internal_from_terminal(-batt.max_discharge_power_w, batt.soc_initial)
        .unwrap();
    match car.evaluate(&d, full, false, &t) {
        Err(Infeasible::EngineOffShort { short_w, .. }) => {
            let p = car.evaluate(&d, full, true, &t).unwrap();
            assert_relative_eq!(short_w, d.shaft_demand_w - p.motor_w, max_relative = 1e-9);
        }
        other => panic!("expected EngineOffShort, got {other:?}"),
    }
    match car.evaluate(&d, full - 1500.0, false, &t) {
        Err(
            e @ Infeasible::BatteryPower {
                terminal_w,
                max_discharge_w,
                ..
            },
        ) => {
            assert!(terminal_w < -max_discharge_w);
            assert!(e.to_string().contains(&format!("{terminal_w:.0} W")), "{e}");
        }
        other => panic!("expected BatteryPower, got {other:?}"),
    }
    assert!(matches!(
        car.evaluate(&d, -60_000.0, true, &t),
        Err(Infeasible::Battery {
            limit: BatteryLimit::PastMaxPower { .. },
            ..
        })
    ));
    // A 5 kW motor on the same battery: the motor is the limit.
    let mut small = common::json("civic_ima_mt");
    small["motor"]["max_power_w"] = serde_json::json!(5000.0);
    let small = Powertrain::assemble(common::parse(&small)).unwrap();
    let d = small
        .demand(
            &steady(7, 16.0, 0.8, 3),
            Some((3, small.gear_ratio(3).unwrap())),
            &t,
        )
        .unwrap();
    match small.evaluate(&d, full, false, &t) {
        Err(
            e @ Infeasible::Motor {
                limit: MotorLimit::ElectricalPower { .. },
                ..
            },
        ) => {
            assert!(e.to_string().starts_with("motor cannot convert"), "{e}")
        }
        other => panic!("expected a motor limit, got {other:?}"),
    }
}

#[test]
fn battery_discriminant_when_a_motor_power_asks_too_much() {
    let car = common::car("civic_ima_mt");
    let d = car
        .demand(
            &steady(3, 14.0, 0.0, 2),
            Some((2, car.gear_ratio(2).unwrap())),
            &v(),
        )
        .unwrap();
    let err = car
        .internal_for_motor_power(&d, 9_500.0, true, &v(), 0.0)
        .unwrap_err();
    let Infeasible::Battery {
        limit: BatteryLimit::Discriminant {
            requested_w, max_w, ..
        },
        ..
    } = err
    else {
        panic!("expected Discriminant, got {err:?}")
    };
    assert!(requested_w > max_w);
    assert!(err.to_string().contains("V_oc²/4R"), "{err}");
    // The same motor power at the initial SOC is fine and round-trips through evaluate.
    let soc = car.battery.as_ref().unwrap().soc_initial;
    let ps = car
        .internal_for_motor_power(&d, 5_000.0, true, &v(), soc)
        .unwrap();
    let p = car.evaluate(&d, ps, true, &v()).unwrap();
    assert_relative_eq!(p.motor_w, 5_000.0, max_relative = 1e-6);
}

#[test]
fn other_limits_name_themselves() {
    let car = common::car("civic_ima_mt");
    let nedc = common::nedc(&car);
    let stop = (0..nedc.n_steps())
        .find(|k| nedc.step(*k).is_standstill())
        .unwrap();
    let d = car.demand(&nedc.step(stop), None, &v()).unwrap();
    match car.evaluate(&d, 0.0, false, &v()) {
        Err(Infeasible::MotorStopped { electrical_w, .. }) => {
            assert_relative_eq!(electrical_w, -car.body.aux_power_w)
        }
        other => panic!("expected MotorStopped, got {other:?}"),
    }
    let conv = common::car("jazz_1.4_mt");
    let d = conv.demand(&nedc.step(stop), None, &v()).unwrap();
    assert!(matches!(
        conv.evaluate(&d, 1000.0, true, &v()),
        Err(Infeasible::NoBattery { internal_w, .. }) if internal_w == 1000.0
    ));
    let err = car.demand(&steady(9, 8.0, 0.5, 0), None, &v()).unwrap_err();
    assert!(matches!(err, StepError::Neutral { k: 9, .. }), "{err:?}");
    assert!(err.to_string().starts_with("t = 9 s: needs "), "{err}");
    let charging = Toggles {
        charging: false,
        ..v()
    };
    let d = car
        .demand(
            &steady(5, 10.0, 0.0, 3),
            Some((3, car.gear_ratio(3).unwrap())),
            &v(),
        )
        .unwrap();
    let err = car.evaluate(&d, 2000.0, true, &charging).unwrap_err();
    assert!(
        matches!(err, Infeasible::ChargingDisabled { k: 5, .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("switched off"), "{err}");
}

#[test]
fn a_cycle_without_gears_needs_a_schedule() {
    let car = common::car("civic_ima_mt");
    let mut bare = cycles::by_name("nedc").unwrap();
    bare.gear = None;
    let k = (0..bare.n_steps())
        .find(|k| !bare.step(*k).is_standstill())
        .unwrap();
    match car.point(&bare, k, 0.0, true, &v()) {
        Err(PointError::Step(StepError::NoGear { k: at })) => assert_eq!(at, k),
        other => panic!("expected NoGear, got {other:?}"),
    }
    // prepare_cycle schedules gears for it.
    let prepared = car.prepare_cycle(&bare).unwrap();
    assert!(prepared.gear.is_some());
    assert!(car.point(&prepared, k, 0.0, true, &v()).is_ok());
}
