//! The E-CVT at steady speed (the study's `F.ecvt/*`, the paper's figure 10), by hand: with
//! the battery idle and the auxiliaries off, at every wheel speed of the curve the ring turns
//! with the wheels through the final drive, EM1 as Willis's equation makes it, the two
//! machines trade power over the bus alone, the wheels take the road load, and power
//! recirculates (EM1 driving, turning backwards) exactly where Willis puts EM1 below zero.

use approx::assert_relative_eq;
use drivetrain::{EngineSpeed, GearMode, Query, Toggles};
use integration::car;

#[test]
fn steady_speed_points_of_the_prius_by_hand() {
    let car = car("prius_ths");
    let t = Toggles {
        auxiliaries: false,
        engine_speed: EngineSpeed::Ool,
        ..Toggles::default()
    };
    let layout = car.layout(&t, GearMode::Cycle);
    let b = car.body();
    let fd = car.transmission().final_drive_ratio();
    let z = match car.transmission().ratios() {
        components::Ratios::Planetary {
            ring_teeth,
            sun_teeth,
            ..
        } => f64::from(ring_teeth) / f64::from(sun_teeth),
        other => panic!("not a planetary set: {other:?}"),
    };
    let soc = car.battery().unwrap().soc_initial;
    let q = Query {
        engine_on: Some(true),
        ..Query::at_soc(soc)
    };
    let (mut driven, mut onset, mut least) = (0, None, None::<(f64, f64)>);
    for w in 3..=130 {
        let wheel = f64::from(w);
        let v = wheel * b.wheel_radius_m;
        let step = cycles::Step {
            k: 0,
            speed_m_s: v,
            accel_m_s2: 0.0,
            v_start_m_s: v,
            v_end_m_s: v,
            grade: 0.0,
            gear: None,
            distance_m: v,
        };
        let Ok(p) = layout.step_of(step, None).best(0.0, &q) else {
            continue;
        };
        if p.engine_w <= 0.0 {
            continue;
        }
        driven += 1;
        let ring = wheel * fd;
        let em2 = p.machine("motor").unwrap();
        let em1 = p.machine("generator").unwrap();
        assert_relative_eq!(em2.speed_rad_s, ring, max_relative = 1e-12);
        let willis = (1.0 + z) * p.engine_speed_rad_s - z * ring;
        assert_relative_eq!(em1.speed_rad_s, willis, max_relative = 1e-9, epsilon = 1e-9);
        let road = (0.5 * b.air_density_kg_m3 * b.drag_coefficient * b.frontal_area_m2 * v * v
            + b.mass_kg * b.gravity_m_s2 * b.rolling_resistance)
            * v;
        assert_relative_eq!(p.wheel_w, road, max_relative = 1e-9);
        assert_eq!(p.battery_internal_w, 0.0);
        let bus = em1.electrical_w + em2.electrical_w + p.unused_electrical_w;
        assert!(
            bus.abs() <= 1e-9 * em1.electrical_w.abs().max(1.0),
            "{wheel} rad/s: {bus} W on the bus"
        );
        // EM1 holds the engine's torque on the sun (negative): it drives, taking power from
        // EM2 through the bus, exactly when Willis turns it backwards.
        assert!(em1.torque_nm < 0.0);
        let recirculates = willis < 0.0;
        assert_eq!(em1.mech_w > 0.0, recirculates, "{wheel} rad/s");
        let eta = p.wheel_w / p.engine_w;
        assert!(eta > 0.0 && eta < 1.0, "{wheel} rad/s: {eta}");
        if recirculates {
            onset.get_or_insert(wheel);
            if least.is_none_or(|(_, e)| eta < e) {
                least = Some((wheel, eta));
            }
        }
    }
    eprintln!("{driven} steady speeds; recirculation from {onset:?} rad/s, least efficient while recirculating {least:?}");
    assert!(driven > 100, "{driven} speeds driven");
    assert!(
        onset.is_some(),
        "the E-CVT on Ω recirculates power at some speed"
    );
}
