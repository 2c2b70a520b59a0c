//! Loss toggles of models I–VI: each changes its own term of the power flow and nothing else.

mod common;

use approx::assert_relative_eq;
use common::toggled::{fields, points, run, same_demands, v};
use drivetrain::Toggles;

#[test]
fn battery_efficiency() {
    let car = common::car("civic_ima_mt");
    let off = Toggles {
        battery_efficiency: false,
        ..v()
    };
    for ps in [-3000.0, 2000.0] {
        let (a, b) = (run(&car, &v(), ps), run(&car, &off, ps));
        same_demands(&a, &b, &[]);
        let on = points(&a);
        assert!(on
            .iter()
            .all(|p| p.battery_terminal_w != p.battery_internal_w));
        // Charging, less is stored than arrives; discharging, more is drawn than leaves.
        assert!(on
            .iter()
            .all(|p| p.battery_terminal_w > p.battery_internal_w));
        let off_pts = points(&b);
        assert!(off_pts.len() > 1000);
        assert!(off_pts
            .iter()
            .all(|p| p.battery_terminal_w == p.battery_internal_w));
    }
}

#[test]
fn motor_efficiency() {
    let car = common::car("civic_ima_mt");
    let off = Toggles {
        motor_efficiency: false,
        ..v()
    };
    let (a, b) = (run(&car, &v(), -3000.0), run(&car, &off, -3000.0));
    same_demands(&a, &b, &[]);
    let off_pts = points(&b);
    assert!(off_pts.len() > 1000);
    for p in off_pts.iter().filter(|p| p.motor().speed_rad_s > 0.0) {
        assert_relative_eq!(
            p.motor().electrical_w,
            p.motor().mech_w,
            max_relative = 1e-12,
            epsilon = 1e-9
        );
    }
    for p in points(&a).iter().filter(|p| p.motor().torque_nm != 0.0) {
        assert!(
            p.motor().electrical_w > p.motor().mech_w,
            "step {}: losses",
            p.k
        );
    }
}

#[test]
fn engine_drag() {
    let car = common::car("civic_ima_mt");
    let off = Toggles {
        engine_drag: false,
        ..v()
    };
    let (a, b) = (run(&car, &v(), 0.0), run(&car, &off, 0.0));
    // Drag changes the drag and what is left for the shaft, nothing else.
    same_demands(&a, &b, &[2, 5]);
    let mut braking_with_drag = 0;
    for ((don, _), (doff, _)) in a.iter().zip(&b) {
        assert_eq!(doff.drag_w, 0.0, "step {}", doff.k);
        assert_relative_eq!(don.drive_w, doff.drive_w + don.drag_w, max_relative = 1e-12);
        if don.braking && don.drag_w > 0.0 {
            braking_with_drag += 1;
        }
    }
    assert!(braking_with_drag > 50, "{braking_with_drag}");
    assert!(points(&b).iter().all(|p| p.drag_w == 0.0));
}

#[test]
fn auxiliaries() {
    for name in ["civic_ima_mt", "jazz_1.4_mt"] {
        let car = common::car(name);
        let off = Toggles {
            auxiliaries: false,
            ..v()
        };
        let (a, b) = (run(&car, &v(), 0.0), run(&car, &off, 0.0));
        let aux = car.body().aux_power_w;
        assert!(aux > 0.0);
        for ((don, pon), (doff, poff)) in a.iter().zip(&b) {
            assert_eq!((doff.aux_electric_w, doff.aux_shaft_w), (0.0, 0.0));
            if let Ok(p) = poff {
                assert_eq!(p.aux_w, 0.0);
            }
            if car.is_hybrid() {
                assert_eq!((don.aux_electric_w, don.aux_shaft_w), (aux, 0.0));
            } else {
                assert_eq!((don.aux_electric_w, don.aux_shaft_w), (0.0, aux));
            }
            if let Ok(p) = pon {
                assert_eq!(p.aux_w, aux);
            }
        }
        if car.is_hybrid() {
            same_demands(&a, &b, &[7]);
        } else {
            // On the crank the load shifts the shaft demand, and braking, what may pass
            // through the gearbox to drag and load (so its loss) and what the brakes take.
            same_demands(&a, &b, &[2, 3, 5, 6, 8]);
        }
    }
}

#[test]
fn constant_eta_s() {
    let car = common::car("civic_ima_mt");
    let eta = 0.8;
    let t = Toggles {
        constant_eta_s: Some(eta),
        ..Toggles::model("VI").unwrap()
    };
    for ps in [-3000.0, 2000.0] {
        let pts = points(&run(&car, &t, ps));
        assert!(pts.len() > 1000);
        for p in pts.iter().filter(|p| p.motor().speed_rad_s > 0.0) {
            assert_eq!(p.battery_terminal_w, p.battery_internal_w);
            if p.motor().electrical_w > 0.0 {
                assert_relative_eq!(
                    p.motor().mech_w,
                    eta * p.motor().electrical_w,
                    max_relative = 1e-12
                );
            } else {
                assert_relative_eq!(
                    p.motor().electrical_w,
                    eta * p.motor().mech_w,
                    max_relative = 1e-12
                );
            }
        }
    }
}

#[test]
fn transmission_losses_and_clutch_slip() {
    let car = common::car("civic_ima_mt");
    let no_trans = Toggles {
        transmission_losses: false,
        ..v()
    };
    let no_slip = Toggles {
        clutch_slip: false,
        ..v()
    };
    let (a, b, c) = (
        run(&car, &v(), 0.0),
        run(&car, &no_trans, 0.0),
        run(&car, &no_slip, 0.0),
    );
    assert!(a.iter().any(|(d, _)| d.transmission_loss_w > 100.0));
    assert!(b.iter().all(|(d, _)| d.transmission_loss_w == 0.0));
    assert!(a.iter().any(|(d, _)| d.clutch_loss_w > 100.0));
    assert!(c.iter().all(|(d, _)| d.clutch_loss_w == 0.0));
    same_demands(&a, &c, &[2, 4]);
    for ((da, _), (db, _)) in a.iter().zip(&b) {
        assert_eq!(da.wheel_w, db.wheel_w);
    }
}

/// `braking_drives_auxiliaries=off` (FASTSim's conventional car): a car without a battery
/// sends no braking power through its clutch, so the friction brakes take every braking joule
/// and the engine carries its auxiliaries; driving steps are unchanged.
#[test]
fn braking_drives_auxiliaries() {
    let car = common::car("jazz_1.4_mt");
    let on = Toggles::CONVENTIONAL;
    let off = Toggles {
        braking_drives_auxiliaries: false,
        ..on
    };
    let (a, b) = (run(&car, &on, 0.0), run(&car, &off, 0.0));
    // What reaches the shaft (2), the transmission (3), drag (5) and the brakes (6) differ.
    same_demands(&a, &b, &[2, 3, 5, 6]);
    let carried = |d: &drivetrain::StepView| d.braking && d.wheel_brake_w < -d.wheel_w - 1.0;
    assert!(
        a.iter().filter(|(d, _)| carried(d)).count() > 20,
        "on: braking wheels drive the crank's auxiliaries and drag"
    );
    let mut braking = 0;
    for ((da, _), (db, pb)) in a.iter().zip(&b) {
        if !db.braking {
            assert_eq!(
                fields(da),
                fields(db),
                "step {}: driving is unchanged",
                db.k
            );
            continue;
        }
        braking += 1;
        assert_eq!(db.wheel_brake_w, -db.wheel_w, "step {}", db.k);
        assert_eq!(db.drag_w, 0.0, "step {}", db.k);
        let p = pb.as_ref().expect("a braking step is feasible");
        assert!(
            p.fuel_g_s > 0.0,
            "step {}: the engine fuels its auxiliaries",
            db.k
        );
    }
    assert!(braking > 100, "{braking} braking steps");
}
