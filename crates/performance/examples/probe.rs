//! Prints a run's summary (development probe).
use drivetrain::{EngineSpeed, Powertrain, Toggles, VehicleFile};
fn main() {
    let name = std::env::args().nth(1).unwrap_or("prius_ths".into());
    let optimal = std::env::args().nth(2).is_some_and(|a| a == "optimal");
    let car = Powertrain::assemble(VehicleFile::resolve(&name).unwrap()).unwrap();
    let s = performance::AccelSettings {
        toggles: Toggles {
            engine_speed: if optimal {
                EngineSpeed::Optimal
            } else {
                EngineSpeed::Ool
            },
            ..Toggles::default()
        },
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let r = performance::accelerate(&car, &s).unwrap();
    let el = t0.elapsed();
    println!(
        "{name}: 0-100 {:?} s, {:?} m, top {:.2} m/s, end {:?}, load {:?}, {} steps, {:.3} s",
        r.time_0_100_s,
        r.distance_0_100_m,
        r.top_speed_m_s,
        r.end,
        r.engine_load,
        r.steps.len(),
        el.as_secs_f64()
    );
    for st in r.steps.iter().step_by(10) {
        println!("t {:5.1} v {:5.2} a {:5.2} wheel {:6.1} eng {:6.1} @ {:5.0} T {:5.1}/{:5.1} mach {:?} batt {:6.1} soc {:.4} g {} r {:.3} {} {:?} | {}", st.time_s, st.speed_m_s, st.accel_m_s2, st.wheel_w/1e3, st.engine_w/1e3, st.engine_speed_rad_s, st.engine_torque_nm, st.engine_full_load_nm, st.machines.iter().map(|m| format!("{} {:.1}kW {:.0}rad/s {:.0}Nm", m.slot, m.mech_w/1e3, m.speed_rad_s, m.torque_nm)).collect::<Vec<_>>(), st.battery_internal_w/1e3, st.soc, st.gear, st.ratio, st.clutch, st.limits, st.next_limit);
    }
}
