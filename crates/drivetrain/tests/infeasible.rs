//! Each infeasibility names its limit: overspeed, WOT, motor and battery limits, neutral, no gear.

mod common;

use approx::assert_relative_eq;
use components::{BatteryLimit, EngineLimit, MotorLimit};
use cycles::Step;
use drivetrain::{GearMode, Infeasible, Powertrain, Query, StepError, Toggles};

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

/// The initial SOC (where the thesis's DP holds the battery).
fn soc0(car: &Powertrain) -> f64 {
    car.battery().map_or(0.5, |b| b.soc_initial)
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
    let layout = car.layout(&v(), GearMode::Cycle);
    let reason = layout.step_of(nedc.step(k), Some(1)).view().unwrap_err();
    let err = StepError::Cannot(reason);
    let Infeasible::Overspeed {
        k: at,
        gear,
        speed_rad_s,
        max_rad_s,
    } = reason
    else {
        panic!("expected Overspeed, got {err:?}")
    };
    assert_eq!((at, gear), (k, 1));
    assert_relative_eq!(max_rad_s, car.engine().max_speed_rad_s());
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
    let layout = car.layout(&v(), GearMode::Cycle);
    let s5 = layout.step_of(step, Some(5));
    let d = s5.view().unwrap();
    let err = s5.at(0.0, true, soc0(&car)).unwrap_err();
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
    assert_relative_eq!(wot_nm, car.engine().max_torque_nm(speed_rad_s).unwrap());
    assert!(torque_nm > wot_nm);
    let msg = err.to_string();
    assert!(msg.contains(&format!("{torque_nm:.1} N·m")), "{msg}");
    assert!(msg.contains(&format!("WOT {wot_nm:.1} N·m")), "{msg}");
    // First gear spins the engine fast enough to deliver it.
    let s1 = layout.step_of(step, Some(1));
    assert!(s1.at(0.0, true, soc0(&car)).is_ok());
}

#[test]
fn motor_only_cannot_exceed_the_motor_or_battery() {
    let car = common::car("civic_ima_mt");
    let t = Toggles {
        engine_off_unloaded: true,
        ..v()
    };
    let layout = car.layout(&t, GearMode::Cycle);
    let s3 = layout.step_of(steady(7, 16.0, 0.8, 3), Some(3));
    let d = s3.view().unwrap();
    assert!(d.drive_w > 20_000.0, "{}", d.drive_w);
    let batt = car.battery().unwrap();
    let soc = batt.soc_initial;
    for i in 0..=80 {
        let ps = -500.0 * f64::from(i);
        let err = s3.at(ps, false, soc).expect_err("20 kW motor-only");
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
    match s3.at(full, false, soc) {
        Err(Infeasible::EngineOffShort { short_w, .. }) => {
            let p = s3.at(full, true, soc).unwrap();
            assert_relative_eq!(short_w, d.drive_w - p.motor().mech_w, max_relative = 1e-9);
        }
        other => panic!("expected EngineOffShort, got {other:?}"),
    }
    match s3.at(full - 1500.0, false, soc) {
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
        s3.at(-60_000.0, true, soc),
        Err(Infeasible::Battery {
            limit: BatteryLimit::PastMaxPower { .. },
            ..
        })
    ));
    // A 5 kW motor on the same battery: the motor is the limit.
    let mut small = common::json("civic_ima_mt");
    small["motor"]["max_power_w"] = serde_json::json!(5000.0);
    let small = Powertrain::assemble(common::parse(&small)).unwrap();
    let small_layout = small.layout(&t, GearMode::Cycle);
    let s3 = small_layout.step_of(steady(7, 16.0, 0.8, 3), Some(3));
    match s3.at(full, false, soc) {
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
    let layout = car.layout(&v(), GearMode::Cycle);
    let s2 = layout.step_of(steady(3, 14.0, 0.0, 2), Some(2));
    let err = s2.internal_for_machine(9_500.0, true, 0.0).unwrap_err();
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
    let soc = car.battery().unwrap().soc_initial;
    let ps = s2.internal_for_machine(5_000.0, true, soc).unwrap();
    let p = s2.at(ps, true, soc).unwrap();
    assert_relative_eq!(p.motor().mech_w, 5_000.0, max_relative = 1e-6);
}

#[test]
fn other_limits_name_themselves() {
    let car = common::car("civic_ima_mt");
    let nedc = common::nedc(&car);
    let stop = (0..nedc.n_steps())
        .find(|k| nedc.step(*k).is_standstill())
        .unwrap();
    let layout = car.layout(&v(), GearMode::Cycle);
    match layout
        .step_of(nedc.step(stop), None)
        .at(0.0, false, soc0(&car))
    {
        Err(Infeasible::MotorStopped { electrical_w, .. }) => {
            assert_relative_eq!(electrical_w, -car.body().aux_power_w)
        }
        other => panic!("expected MotorStopped, got {other:?}"),
    }
    let conv = common::car("jazz_1.4_mt");
    let conv_layout = conv.layout(&v(), GearMode::Cycle);
    assert!(matches!(
        conv_layout.step_of(nedc.step(stop), None).at(1000.0, true, 0.5),
        Err(Infeasible::NoBattery { internal_w, .. }) if internal_w == 1000.0
    ));
    let reason = layout
        .step_of(steady(9, 8.0, 0.5, 0), None)
        .view()
        .unwrap_err();
    assert!(
        matches!(reason, Infeasible::Neutral { k: 9, .. }),
        "{reason:?}"
    );
    let err = StepError::Cannot(reason);
    assert!(err.to_string().starts_with("t = 9 s: needs "), "{err}");
    let charging = Toggles {
        charging: false,
        ..v()
    };
    let no_charging = car.layout(&charging, GearMode::Cycle);
    let err = no_charging
        .step_of(steady(5, 10.0, 0.0, 3), Some(3))
        .at(2000.0, true, soc0(&car))
        .unwrap_err();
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
    let layout = car.layout(&v(), GearMode::Cycle);
    let q = Query::at_soc(soc0(&car));
    match layout.step(&bare, k).at(0.0, true, q.soc) {
        Err(Infeasible::NoGear { k: at }) => assert_eq!(at, k),
        other => panic!("expected NoGear, got {other:?}"),
    }
    // prepare_cycle schedules gears for it.
    let prepared = layout.prepare_cycle(&bare).unwrap();
    assert!(prepared.gear.is_some());
    assert!(layout.step(&prepared, k).best(0.0, &q).is_ok());
}
