//! `body.aux_drive`: a hybrid's auxiliaries on the battery bus (default) or on the crank,
//! where they are shaft demand while the shaft turns and stop with the engine at standstill.

mod common;

use approx::assert_relative_eq;
use common::toggled::{run, v};
use drivetrain::{AuxDrive, GearMode, Powertrain};

fn on_crank(name: &str) -> Powertrain {
    let mut j = common::json(name);
    j["body"]["aux_drive"] = serde_json::json!("crank");
    Powertrain::assemble(common::parse(&j)).expect("assembles")
}

#[test]
fn aux_on_the_crank_move_from_the_bus_to_the_shaft() {
    for name in ["civic_ima_mt", "civic_ima_cvt"] {
        let bus = common::car(name);
        let crank = on_crank(name);
        assert_eq!(bus.body().aux_drive, AuxDrive::Bus);
        assert_eq!(crank.body().aux_drive, AuxDrive::Crank);
        let aux = bus.body().aux_power_w;
        let (a, b) = (run(&bus, &v(), 0.0), run(&crank, &v(), 0.0));
        // The load changes sides; a launch may slip at another speed, and the steps
        // with the clutch closed in both keep their wheels and losses.
        assert_eq!(a.len(), b.len());
        let mut moving = 0;
        for ((da, _), (db, _)) in a.iter().zip(&b) {
            assert_eq!(da.aux_electric_w, aux);
            assert_eq!(da.aux_shaft_w, 0.0);
            assert_eq!(db.aux_electric_w, 0.0);
            assert_eq!(db.aux_shaft_w, aux);
            let closed = |c| c == drivetrain::ClutchState::Closed;
            // (A CVT's ratio follows the drive power, and the lumped inertia the ratio.)
            if !da.braking && closed(da.clutch) && closed(db.clutch) && da.ratio == db.ratio {
                assert_eq!(da.wheel_w, db.wheel_w);
                assert_eq!(da.transmission_loss_w, db.transmission_loss_w);
                assert_relative_eq!(db.drive_w, da.drive_w + aux, max_relative = 1e-12);
                moving += 1;
            }
        }
        assert!(moving > 250, "{name}: {moving} steps compared");
    }
}

#[test]
fn crank_aux_stop_with_the_engine_at_standstill() {
    let bus = common::car("civic_ima_mt");
    let crank = on_crank("civic_ima_mt");
    let nedc = common::nedc(&bus);
    let k = (0..nedc.n_steps())
        .find(|k| nedc.step(*k).is_standstill())
        .expect("NEDC stands still");
    let soc = 0.5;
    for (car, aux_on_battery) in [(&bus, true), (&crank, false)] {
        let layout = car.layout(&v(), GearMode::Cycle);
        let step = layout.step(&nedc, k);
        let off = step.at(0.0, false, soc);
        let aux = car.body().aux_power_w;
        if aux_on_battery {
            // Idle stop with nothing from the battery cannot feed the bus's auxiliaries.
            assert!(off.is_err(), "{off:?}");
        } else {
            let p = off.expect("the belt-driven auxiliaries stop with the engine");
            assert_eq!(p.aux_w, 0.0);
            assert_eq!(p.fuel_g_s, 0.0);
            // Idling, the engine drives them.
            let on = step.at(0.0, true, soc).unwrap();
            assert_eq!(on.aux_w, aux);
            assert_relative_eq!(on.shaft_demand_w, aux);
        }
    }
}
