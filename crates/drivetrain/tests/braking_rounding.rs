//! A conventional car's braking steps with the clutch closed leave nothing to the engine:
//! where drag and the crank's auxiliaries take what comes back through the drivetrain, the
//! sums leave about 1e-13 W of rounding, which must not load the engine (issue 26: that
//! burned the map's zero-torque fuel instead of the idle fuel and said "E" instead of
//! "brake"). Engine drag off (models I–IV) is where it showed.

mod common;

use common::toggled::run;
use drivetrain::{ClutchState, Mode, Toggles};

#[test]
fn braking_with_the_clutch_closed_leaves_the_engine_unloaded() {
    for name in ["jazz_1.4_mt", "civic_1.3_conventional"] {
        let car = common::car(name);
        let idle = car.engine().idle_fuel_g_s;
        for drag in [false, true] {
            let t = Toggles {
                engine_drag: drag,
                ..Toggles::CONVENTIONAL
            };
            let mut braking = 0;
            for (d, p) in run(&car, &t, 0.0) {
                if !(d.braking && d.clutch == ClutchState::Closed) {
                    continue;
                }
                let p = p.unwrap_or_else(|e| panic!("{name}, step {}: {e}", d.k));
                assert_eq!(p.engine_w, 0.0, "{name}, drag {drag}, step {}", d.k);
                assert_eq!(p.engine_torque_nm, 0.0, "{name}, drag {drag}, step {}", d.k);
                assert_eq!(p.mode, Mode::Brake, "{name}, drag {drag}, step {}", d.k);
                assert_eq!(p.fuel_g_s, idle, "{name}, drag {drag}, step {}", d.k);
                braking += 1;
            }
            assert!(braking > 50, "{name}: {braking} braking steps");
        }
    }
}
