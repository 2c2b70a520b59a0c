//! Energy balance at every NEDC step: shaft, electrical bus and engine, for every preset.

mod common;

use approx::assert_relative_eq;
use components::{EngineLimit, MotorLimit};
use drivetrain::{ClutchState, GearMode, Infeasible, OperatingPoint, Powertrain, Query, Toggles};

/// Checks one point's balances; returns nothing, panics with the step on a violation.
fn check_point(car: &Powertrain, p: &OperatingPoint) {
    let k = p.k;
    let aux_shaft = if car.is_hybrid() { 0.0 } else { p.aux_w };
    let aux_electric = if car.is_hybrid() { p.aux_w } else { 0.0 };
    let supply = p.engine_w + p.machines_mech_w();
    let uses = p.wheel_w
        + p.transmission_loss_w
        + p.clutch_loss_w
        + p.drag_w
        + p.friction_brake_w
        + aux_shaft;
    let scale = [
        p.engine_w,
        p.motor().mech_w,
        p.wheel_w,
        p.transmission_loss_w,
        p.clutch_loss_w,
        p.drag_w,
        p.friction_brake_w,
        p.aux_w,
    ]
    .iter()
    .fold(1.0_f64, |m, x| m.max(x.abs()));
    assert!(
        (supply - uses).abs() <= 1e-9 * scale,
        "step {k}: shaft supply {supply} != use {uses} ({p:?})"
    );
    // Electrical bus: what leaves the store feeds the motor, the auxiliaries and the I²R loss.
    let bus = p.machines_electrical_w() + aux_electric + p.battery_loss_w() + p.unused_electrical_w;
    let escale = [p.battery_internal_w, p.motor().electrical_w, p.aux_w]
        .iter()
        .fold(1.0_f64, |m, x| m.max(x.abs()));
    assert!(
        (-p.battery_internal_w - bus).abs() <= 1e-9 * escale,
        "step {k}: electrical {} != {bus}",
        -p.battery_internal_w
    );
    // Every loss is a loss.
    for (what, x) in [
        ("battery", p.battery_loss_w()),
        ("motor", p.machine_loss_w()),
        ("transmission", p.transmission_loss_w),
        ("clutch", p.clutch_loss_w),
        ("drag", p.drag_w),
        ("friction brake", p.friction_brake_w),
    ] {
        assert!(x >= -1e-9 * scale, "step {k}: {what} loss {x}");
    }
    assert!(p.engine_w >= 0.0 && p.fuel_g_s >= 0.0, "step {k}");
    if p.engine_w > 0.0 {
        // Fuel power times brake efficiency is the brake power (eq. 2.1–2.4).
        let eta = car
            .engine()
            .efficiency(p.engine_speed_rad_s, p.engine_torque_nm)
            .unwrap();
        assert!(eta > 0.0 && eta < 0.45, "step {k}: η {eta}");
        assert_relative_eq!(
            p.fuel_g_s * car.engine().lhv_j_g * eta,
            p.engine_w,
            max_relative = 1e-9
        );
        assert_relative_eq!(
            p.engine_speed_rad_s * p.engine_torque_nm,
            p.engine_w,
            max_relative = 1e-12
        );
    }
    if p.engine_on && p.engine_w == 0.0 {
        assert_eq!(
            p.fuel_g_s,
            car.engine().idle_fuel_g_s,
            "step {k}: unloaded engine idles"
        );
    }
}

/// Runs the balance at every step for each internal power; returns the feasible share.
fn run(name: &str, internal: &[f64]) -> Vec<f64> {
    let car = common::car(name);
    let nedc = common::nedc(&car);
    let layout = car.layout(&Toggles::model("V").unwrap(), GearMode::Cycle);
    let q = Query {
        engine_on: Some(true),
        ..Query::at_soc(car.battery().map_or(0.5, |b| b.soc_initial))
    };
    internal
        .iter()
        .map(|&ps| {
            let mut ok = 0;
            for k in 0..nedc.n_steps() {
                if let Ok(p) = layout.step(&nedc, k).best(ps, &q) {
                    assert_eq!(p.battery_internal_w, ps);
                    check_point(&car, &p);
                    ok += 1;
                }
            }
            f64::from(ok) / nedc.n_steps() as f64
        })
        .collect()
}

#[test]
fn hybrid_balances_at_every_step() {
    for name in common::HYBRID {
        let share = run(name, &[-3000.0, 0.0, 2000.0]);
        assert!(
            share.iter().all(|s| *s > 0.9),
            "{name}: feasible shares {share:?}"
        );
    }
}

/// ADVISOR's measured Insight maps cover less than the presets' models: the fuel map starts
/// at 7.6 N·m and the motor converts only its map's electrical range at each speed. Every
/// feasible point balances, and every other step is infeasible for exactly those reasons
/// (measured NEDC steps feasible at −3 / 0 / +2 kW: 1061 / 808 / 745 of 1180, against all
/// 1180 for the presets).
#[test]
fn measured_map_hybrid_balances_wherever_feasible_and_is_infeasible_only_outside_its_maps() {
    for name in common::HYBRID_MEASURED_MAPS {
        let car = common::car(name);
        let nedc = common::nedc(&car);
        let layout = car.layout(&Toggles::model("V").unwrap(), GearMode::Cycle);
        let q = Query {
            engine_on: Some(true),
            ..Query::at_soc(car.battery().unwrap().soc_initial)
        };
        for ps in [-3000.0, 0.0, 2000.0] {
            let mut feasible = 0;
            for k in 0..nedc.n_steps() {
                match layout.step(&nedc, k).best(ps, &q) {
                    Ok(p) => {
                        assert_eq!(p.battery_internal_w, ps);
                        check_point(&car, &p);
                        feasible += 1;
                    }
                    Err(Infeasible::Engine {
                        limit:
                            EngineLimit::OutsideMap {
                                torque_nm, min_nm, ..
                            },
                        ..
                    }) => assert!(torque_nm < min_nm, "{name} step {k}: {torque_nm} N·m"),
                    Err(Infeasible::Motor {
                        limit: MotorLimit::ElectricalPower { .. },
                        ..
                    }) => {}
                    Err(e) => panic!("{name} step {k} at {ps} W: {e}"),
                }
            }
            // The balance is checked on most steps, not on a handful.
            assert!(
                feasible * 2 > nedc.n_steps(),
                "{name} at {ps} W: {feasible} feasible"
            );
        }
    }
}

#[test]
fn conventional_balances_at_every_step() {
    for name in common::CONVENTIONAL {
        let share = run(name, &[0.0]);
        assert!(share[0] > 0.95, "{name}: feasible share {share:?}");
    }
}

#[test]
fn wheel_power_follows_the_lumped_inertia_equation() {
    // F = (m + J_tot / r²)·a + ½ρ c_d A v² + m g c_r, J_tot = J_w + J_shaft (i i_fd)² (eq. 2.20–2.33).
    let car = common::car("civic_ima_mt");
    let nedc = common::nedc(&car);
    let layout = car.layout(&Toggles::model("V").unwrap(), GearMode::Cycle);
    let b = car.body();
    let fd = car.transmission().final_drive_ratio();
    let mut closed = 0;
    for k in 0..nedc.n_steps() {
        let step = nedc.step(k);
        let Ok(d) = layout.step(&nedc, k).view() else {
            continue;
        };
        if d.clutch != ClutchState::Closed {
            continue;
        }
        let i = d.ratio * fd;
        let j_shaft = car.engine().inertia_kg_m2 + car.motor().unwrap().inertia_kg_m2;
        let m = b.mass_kg + (b.wheel_inertia_kg_m2 + j_shaft * i * i) / b.wheel_radius_m.powi(2);
        let v = step.speed_m_s;
        let f = m * step.accel_m_s2
            + 0.5 * b.air_density_kg_m3 * b.drag_coefficient * b.frontal_area_m2 * v * v
            + b.mass_kg * b.gravity_m_s2 * b.rolling_resistance;
        assert_relative_eq!(d.wheel_w, f * v, max_relative = 1e-12);
        assert_relative_eq!(
            d.shaft_speed_rad_s,
            v / b.wheel_radius_m * i,
            max_relative = 1e-12
        );
        closed += 1;
    }
    assert!(closed > 600, "{closed} closed-clutch steps");
}

#[test]
fn clutch_is_open_at_standstill_and_slips_at_launch() {
    for name in ["civic_ima_mt", "jazz_1.4_mt"] {
        let car = common::car(name);
        let nedc = common::nedc(&car);
        let layout = car.layout(&Toggles::model("V").unwrap(), GearMode::Cycle);
        let engage = car
            .parts()
            .clutch
            .as_ref()
            .unwrap()
            .engage_wheel_speed_rad_s();
        let (mut slipping, mut launches) = (0, 0);
        for k in 0..nedc.n_steps() {
            let step = nedc.step(k);
            let d = layout.step(&nedc, k).view().unwrap();
            if step.is_standstill() {
                assert_eq!(d.clutch, ClutchState::Open, "{name} step {k}");
                assert_eq!(d.wheel_w, 0.0);
                assert_eq!(d.shaft_speed_rad_s, car.engine().idle_speed_rad_s);
            }
            if d.clutch == ClutchState::Slipping {
                let wheel_speed = d.speed_m_s / car.body().wheel_radius_m;
                assert!(d.clutch_loss_w > 0.0, "{name} step {k}: slip costs");
                assert!(
                    wheel_speed < engage
                        || wheel_speed * d.ratio * car.transmission().final_drive_ratio()
                            < car.engine().idle_speed_rad_s
                );
                slipping += 1;
            }
            if k > 0 && nedc.step(k - 1).is_standstill() && !step.is_standstill() {
                assert_eq!(d.clutch, ClutchState::Slipping, "{name} step {k}: launch");
                launches += 1;
            }
        }
        // Four ECE runs of three launches each, one EUDC launch.
        assert_eq!(launches, 13, "{name}");
        assert!(
            (13..=100).contains(&slipping),
            "{name}: {slipping} slipping steps"
        );
    }
}
