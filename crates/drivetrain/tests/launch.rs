//! The clutch owns the launch: the engine side slips at idle speed where the engine can
//! deliver there, and the revs rise (with their slip loss) only where it cannot.

mod common;

use approx::assert_relative_eq;
use cycles::Step;
use drivetrain::{ClutchState, GearMode, Query, Toggles};

/// A launch from standstill in first gear with mean acceleration `accel_m_s2` over 1 s.
fn launch(accel_m_s2: f64) -> Step {
    Step {
        k: 3,
        speed_m_s: 0.5 * accel_m_s2,
        accel_m_s2,
        v_start_m_s: 0.0,
        v_end_m_s: accel_m_s2,
        grade: 0.0,
        gear: Some(1),
        distance_m: 0.5 * accel_m_s2,
    }
}

#[test]
fn a_gentle_launch_slips_at_idle_speed() {
    let car = common::car("civic_ima_mt");
    let layout = car.layout(&Toggles::model("V").unwrap(), GearMode::Cycle);
    let v = layout.step_of(launch(1.0), Some(1)).view().unwrap();
    assert_eq!(v.clutch, ClutchState::Slipping);
    assert_eq!(v.shaft_speed_rad_s, car.engine().idle_speed_rad_s);
}

#[test]
fn a_hard_launch_raises_the_revs_and_pays_their_slip() {
    let car = common::car("civic_ima_mt");
    let layout = car.layout(&Toggles::model("V").unwrap(), GearMode::Cycle);
    let idle = car.engine().idle_speed_rad_s;
    let fd = car.transmission().final_drive_ratio();
    let r_w = car.body().wheel_radius_m;
    let (mut raised, mut feasible) = (0, 0);
    for i in 0..200 {
        let a = 4.0 + 0.002 * f64::from(i);
        let step = layout.step_of(launch(a), Some(1));
        let Ok(v) = step.view() else { continue };
        assert_eq!(v.clutch, ClutchState::Slipping, "a = {a}");
        // What the engine and the motor together give at idle speed, against the torque
        // the clutch carries.
        let w_out = v.speed_m_s / r_w * common::gear_ratio(&car, 1) * fd;
        let torque = (v.drive_w - v.clutch_loss_w) / w_out;
        let at_idle = car.engine().max_torque_nm(idle).unwrap()
            + car.motor().unwrap().torque_range_nm(idle).unwrap().1;
        if torque <= at_idle {
            assert_eq!(v.shaft_speed_rad_s, idle, "a = {a}: idle is enough");
            continue;
        }
        if v.shaft_speed_rad_s > idle {
            raised += 1;
            assert_relative_eq!(
                v.clutch_loss_w,
                (v.shaft_speed_rad_s - w_out) * torque,
                max_relative = 1e-9
            );
            // The motor at its most and the engine drive the raised launch.
            let ps = step
                .internal_for_machine(v.machine_max_w, true, 0.5)
                .unwrap();
            let p = step
                .at(ps, true, 0.5)
                .unwrap_or_else(|e| panic!("a = {a}: the raised launch is drivable: {e}"));
            assert_eq!(
                step.best(ps, &Query::at_soc(0.5)).unwrap().fuel_g_s,
                p.fuel_g_s
            );
            assert_eq!(p.engine_speed_rad_s, v.shaft_speed_rad_s);
            feasible += 1;
        }
    }
    assert!(
        raised >= 3 && feasible >= 3,
        "{raised} raised, {feasible} feasible"
    );
}

#[test]
fn slip_speed_is_the_lowest_speed_with_capacity_and_reserve() {
    let car = common::car("civic_ima_mt");
    let clutch = car.parts().clutch.as_ref().unwrap();
    let capacity = |w: f64| 100.0 + 0.5 * (w - 80.0);
    // Enough at idle: idle, or the output speed if that is faster.
    assert_eq!(
        clutch.slip_speed_rad_s(50.0, 80.0, 99.0, 600.0, &capacity),
        80.0
    );
    assert_eq!(
        clutch.slip_speed_rad_s(90.0, 80.0, 99.0, 600.0, &capacity),
        90.0
    );
    // Not enough: the speed where capacity covers 1.01 × the torque.
    let w = clutch.slip_speed_rad_s(50.0, 80.0, 150.0, 600.0, &capacity);
    assert!(capacity(w) >= 1.01 * 150.0, "{w}");
    assert_relative_eq!(capacity(w), 1.01 * 150.0, max_relative = 1e-6);
    // Only the torque peak covers it, without the reserve: the peak's speed.
    let peaked = |w: f64| 150.0 - 0.5 * (w - 100.0).abs();
    let w = clutch.slip_speed_rad_s(50.0, 80.0, 149.0, 600.0, &peaked);
    assert!(w > 80.0 && peaked(w) >= 149.0, "{w}");
    // No speed is enough: idle, and the step stays infeasible.
    assert_eq!(
        clutch.slip_speed_rad_s(50.0, 80.0, 1e6, 600.0, &capacity),
        80.0
    );
}
