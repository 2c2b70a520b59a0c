//! Times one forward simulation of the NEDC with the thesis's power split (release build):
//! `cargo run --release -p rules --example time_sim`. Prints the median of 1000 runs on a
//! prepared cycle, of 100 full `simulate` calls (preparation and charging optimum incl.),
//! and the parts of the preparation: the drivetrain's per-step demands and the charging
//! optimum.

use drivetrain::{GearMode, Powertrain, Toggles, VehicleFile};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    if std::env::args().any(|a| a == "--parts") {
        return parts();
    }
    let car = Powertrain::assemble(VehicleFile::resolve("civic_ima_mt")?)?;
    let nedc = cycles::by_name("nedc")?;
    let t = Toggles::model("V").ok_or("model V")?;
    let opts = rules::SimOptions::default();
    let layout = car.layout(&t, GearMode::Cycle);
    let prep = rules::Prepared::new(&car, layout.as_ref(), &nedc, &opts)?;
    let mut ps = rules::PowerSplit::default();
    let mut times = Vec::with_capacity(1000);
    let mut fuel = 0.0;
    for _ in 0..1000 {
        let t0 = Instant::now();
        let run = prep.run(&mut ps)?;
        times.push(t0.elapsed().as_secs_f64());
        fuel = run.fuel_g;
    }
    let steps = prep.cycle().n_steps() as f64;
    let m = median(times);
    println!(
        "prepared NEDC run: median {:.3} ms over 1000 runs ({:.0} ns/step), fuel {fuel:.1} g",
        m * 1e3,
        m / steps * 1e9
    );
    let mut full = Vec::with_capacity(100);
    for _ in 0..100 {
        let t0 = Instant::now();
        rules::simulate(&car, &nedc, &mut ps, &t, &opts)?;
        full.push(t0.elapsed().as_secs_f64());
    }
    println!(
        "full simulate (prepare + charging optimum + run): median {:.3} ms over 100 runs",
        median(full) * 1e3
    );
    let c = car.prepare_cycle(&nedc)?;
    let t0 = Instant::now();
    for _ in 0..100 {
        for k in 0..c.n_steps() {
            std::hint::black_box(layout.step(&c, k).view()?);
        }
    }
    println!(
        "step models and views: {:.3} ms",
        t0.elapsed().as_secs_f64() * 10.0
    );
    let t0 = Instant::now();
    for _ in 0..100 {
        std::hint::black_box(car.prepare_cycle(&nedc)?);
    }
    println!("prepare_cycle: {:.3} ms", t0.elapsed().as_secs_f64() * 10.0);
    let t0 = Instant::now();
    for _ in 0..100 {
        rules::charging_optimum(&car, &t)?;
    }
    println!(
        "charging optimum: {:.3} ms",
        t0.elapsed().as_secs_f64() * 10.0
    );
    Ok(())
}

/// The parts of a one-shot simulation, timed apart.
fn parts() -> Result<(), Box<dyn std::error::Error>> {
    let car = Powertrain::assemble(VehicleFile::resolve("civic_ima_mt")?)?;
    let nedc = cycles::by_name("nedc")?;
    let t = Toggles::model("V").ok_or("model V")?;
    let opts = rules::SimOptions::default();
    let time = |what: &str, f: &mut dyn FnMut()| {
        let mut v = Vec::new();
        for _ in 0..200 {
            let t0 = Instant::now();
            f();
            v.push(t0.elapsed().as_secs_f64());
        }
        println!("{what}: {:.3} ms", median(v) * 1e3);
    };
    time("layout", &mut || {
        std::hint::black_box(car.layout(&t, GearMode::Cycle));
    });
    let layout = car.layout(&t, GearMode::Cycle);
    time("prepared (steps, views, charging)", &mut || {
        std::hint::black_box(rules::Prepared::new(&car, layout.as_ref(), &nedc, &opts).unwrap());
    });
    time("one-shot simulate", &mut || {
        let mut ps = rules::PowerSplit::default();
        std::hint::black_box(rules::simulate(&car, &nedc, &mut ps, &t, &opts).unwrap());
    });
    time("charging optimum", &mut || {
        std::hint::black_box(rules::charging_optimum(&car, &t).unwrap());
    });
    Ok(())
}
