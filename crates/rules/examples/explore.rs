//! Scratch exploration (temporary).
use drivetrain::{Powertrain, Toggles, VehicleFile};
fn main() {
    let car = Powertrain::assemble(VehicleFile::resolve("civic_ima_mt").unwrap()).unwrap();
    let name = std::env::args().nth(1).unwrap_or("nedc".into());
    let cycle = cycles::by_name(&name).unwrap();
    let t = Toggles::model("V").unwrap();
    let spec = problem::Spec {
        toggles: t,
        grid_j: 100.0,
        gear: problem::GearMode::Cycle,
    };
    let t0 = std::time::Instant::now();
    let run = problem::optimize_named(&car, &cycle, &spec, "V").unwrap();
    eprintln!(
        "dp {:.2}s fuel {:.1} g {:.3} l/100km modes {:?}",
        t0.elapsed().as_secs_f64(),
        run.result.fuel_g,
        run.result.fuel_l_per_100km,
        run.result.detail.mode_seconds
    );
    println!("k,mode,gear,shaft_w,speed,torque,motor_w,motor_t,engine_w,fuel,soc");
    let c = &run.problem.cycle;
    for (k, p) in run.points.iter().enumerate() {
        let d = car.demand(&c.step(k), car.engaged(c, k), &t).unwrap();
        println!(
            "{k},{},{},{:.0},{:.1},{:.2},{:.0},{:.2},{:.0},{:.4},{:.4}",
            p.mode.name(),
            p.gear,
            d.shaft_demand_w,
            d.shaft_speed_rad_s,
            d.shaft_demand_w / d.shaft_speed_rad_s,
            p.motor_w,
            p.motor_torque_nm,
            p.engine_w,
            p.fuel_g_s,
            run.soc[k + 1]
        );
    }
}
