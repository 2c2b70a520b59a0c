//! `cargo xtask bench`: the optimiser's speed and memory on the thesis's problem.

use crate::cmd_basic::load;
use drivetrain::Toggles;
use problem::{GearMode, Spec};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Peak resident memory of this process so far (Linux), in MB.
pub fn peak_rss_mb() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

fn one(grid_j: f64, runs: usize) -> Result<(), String> {
    one_of("civic_ima_mt", grid_j, runs)
}

fn one_of(vehicle: &str, grid_j: f64, runs: usize) -> Result<(), String> {
    let car = load(vehicle)?;
    let nedc = cycles::by_name("nedc").map_err(|e| e.to_string())?;
    let spec = Spec {
        toggles: Toggles::model("V").unwrap_or_default(),
        grid_j,
        gear: GearMode::Cycle,
        best_effort: false,
    };
    let mut build = Vec::new();
    let mut solve = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let p = problem::build(&car, &nedc, &spec).map_err(|e| e.to_string())?;
        build.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let sol = dp::solve(&p.grid, &p.cost).map_err(|e| e.to_string())?;
        solve.push(t.elapsed().as_secs_f64());
        last = Some((p, sol));
    }
    let Some((p, sol)) = last else {
        return Err("no runs".into());
    };
    let (nx, nu, nt) = (p.grid.n_states, p.grid.u_steps.len(), p.cost.n_steps());
    let ms = median(solve.clone());
    let ops = nx as f64 * nu as f64 * nt as f64;
    say!(
        "{vehicle}, NEDC model V, {grid_j} J: {nx} states x {nu} controls x {nt} steps; cost matrix median {:.4} s, solve (incl. backtracking) median {:.4} s, min {:.4} s over {runs} runs; {:.2e} state-control-steps/s; fuel {:.3} g",
        median(build),
        ms,
        solve.iter().copied().fold(f64::INFINITY, f64::min),
        ops / ms,
        sol.total_cost
    );
    Ok(())
}

/// The forward simulation of NEDC under the thesis's power split: on a prepared cycle (step
/// demands computed once, as the derivation reuses them) and one-shot (all included).
fn forward(runs: usize) -> Result<(), String> {
    let car = load("civic_ima_mt")?;
    let nedc = cycles::by_name("nedc").map_err(|e| e.to_string())?;
    let t = Toggles::model("V").unwrap_or_default();
    let opts = rules::SimOptions::default();
    let layout = car.layout(&t, drivetrain::GearMode::Cycle);
    let prepared =
        rules::Prepared::new(&car, layout.as_ref(), &nedc, &opts).map_err(|e| e.to_string())?;
    let n = runs * 50;
    let mut loop_s = Vec::with_capacity(n);
    let mut once_s = Vec::with_capacity(n);
    for _ in 0..n {
        let mut c = rules::controller_by_name_or_path("power-split").map_err(|e| e.to_string())?;
        let t0 = Instant::now();
        prepared.run(c.as_mut()).map_err(|e| e.to_string())?;
        loop_s.push(t0.elapsed().as_secs_f64());
        let mut c = rules::controller_by_name_or_path("power-split").map_err(|e| e.to_string())?;
        let t0 = Instant::now();
        rules::simulate(&car, &nedc, c.as_mut(), &t, &opts).map_err(|e| e.to_string())?;
        once_s.push(t0.elapsed().as_secs_f64());
    }
    say!(
        "forward simulation of NEDC (power split): {:.3} ms median on a prepared cycle ({:.0} ns/step), {:.3} ms one-shot incl. step demands and charging optimum ({n} runs)",
        median(loop_s.clone()) * 1e3,
        median(loop_s) * 1e9 / nedc.n_steps() as f64,
        median(once_s) * 1e3
    );
    Ok(())
}

/// Full-throttle runs to 45 m/s (crates/performance) of the cars the paper compares.
fn full_throttle(runs: usize) -> Result<(), String> {
    for name in [
        "prius_ths",
        "civic_ima_cvt",
        "civic_cvt_conventional",
        "civic_ima_mt",
    ] {
        let car = load(name)?;
        let s = performance::AccelSettings::default();
        let mut t = Vec::with_capacity(runs);
        let mut steps = 0;
        for _ in 0..runs {
            let t0 = Instant::now();
            let r = performance::accelerate(&car, &s).map_err(|e| e.to_string())?;
            t.push(t0.elapsed().as_secs_f64());
            steps = r.steps.len();
        }
        say!(
            "full-throttle run of {name} to {} m/s: {:.1} ms median ({steps} steps of {} s, {runs} runs)",
            s.top_speed_m_s,
            median(t) * 1e3,
            s.dt_s
        );
    }
    Ok(())
}

/// 100 designs (motor 5–9.5 kW × 20–38 modules, every one valid) × NEDC, DP model V at
/// 100 J, on every core: the sweep's throughput. The machine may be shared, so the minimum
/// over runs is the figure.
fn sweep_throughput(runs: usize) -> Result<(), String> {
    use rayon::prelude::*;
    let text = r#"{"name": "bench", "vehicle": "civic_ima_mt",
      "axes": [
        {"name": "motor_rated_w", "path": "/motor", "op": "motor_power",
         "range": {"from": 5000, "to": 9500, "step": 500}},
        {"name": "modules", "path": "/battery", "op": "battery_modules", "base_modules": 20,
         "range": {"from": 20, "to": 38, "step": 2}, "scale_also": ["/motor/rated_voltage_v"]}],
      "cycles": ["nedc"], "methods": [{"type": "dp", "model": "V", "grid_j": 100}]}"#;
    let s = sweep::Sweep::from_json("bench", text, std::path::Path::new("."))
        .map_err(|e| e.to_string())?;
    let n = s.n_designs();
    let cores = rayon::current_num_threads();
    let mut walls = Vec::new();
    for _ in 0..runs {
        let t = Instant::now();
        let ok = (0..n)
            .into_par_iter()
            .map(|id| s.run_design(id))
            .filter(|r| r.rows.iter().all(|row| row.status == sweep::Status::Ok))
            .count();
        walls.push(t.elapsed().as_secs_f64());
        if ok != n {
            return Err(format!(
                "sweep bench: {} of {n} designs did not solve",
                n - ok
            ));
        }
    }
    let best = walls.iter().copied().fold(f64::INFINITY, f64::min);
    say!(
        "sweep: {n} designs x NEDC, DP model V at 100 J on {cores} cores: min {best:.2} s, median {:.2} s over {runs} runs; {:.2} designs per core-second ({:.3} core-s per design)",
        median(walls.clone()),
        n as f64 / (best * cores as f64),
        best * cores as f64 / n as f64
    );
    Ok(())
}

/// The online controllers deciding a whole NEDC on a prepared cycle (step models built once,
/// as in a car whose models are compiled in): the target is 4 ms a cycle for ECMS and
/// A-ECMS (issue 28), 20 ms for the rules.
fn online(runs: usize) -> Result<(), String> {
    let car = load("civic_ima_mt")?;
    let nedc = cycles::by_name("nedc").map_err(|e| e.to_string())?;
    let t = Toggles::model("V").unwrap_or_default();
    let layout = car.layout(&t, drivetrain::GearMode::Cycle);
    let prepared = rules::Prepared::new(&car, layout.as_ref(), &nedc, &Default::default())
        .map_err(|e| e.to_string())?;
    // The NEDC costate of the 100 J DP (`derive --kind ecms`).
    let s = 6.99e-5;
    let controllers: [(&str, Box<dyn rules::Controller>); 4] = [
        (
            "ECMS",
            Box::new(rules::Ecms {
                equivalence_g_per_j: s,
            }),
        ),
        ("A-ECMS", Box::new(rules::AEcms::new(s))),
        ("Honda IMA", Box::new(rules::HondaIma::default())),
        ("torque split", Box::new(rules::TorqueSplit::default())),
    ];
    let n = runs * 5;
    for (name, c) in controllers {
        let target_ms = if name.contains("ECMS") { 4 } else { 20 };
        let mut times = Vec::with_capacity(n);
        for _ in 0..n {
            let mut c = c.clone();
            let t0 = Instant::now();
            prepared.run(c.as_mut()).map_err(|e| e.to_string())?;
            times.push(t0.elapsed().as_secs_f64());
        }
        let min = times.iter().copied().fold(f64::INFINITY, f64::min);
        say!(
            "online controller {name} deciding a whole NEDC: {:.2} ms median, {:.2} ms min ({n} runs; target {target_ms} ms)",
            median(times) * 1e3,
            min * 1e3
        );
    }
    Ok(())
}

/// The receding-horizon DP (`horizon_dp`, 30 s preview on the DP's 100 J grid) driving a
/// whole NEDC forward, a DP of the window ahead at every step: the seconds a cycle (min over
/// the runs) and what one step costs.
fn horizon(runs: usize) -> Result<f64, String> {
    let car = load("civic_ima_mt")?;
    let nedc = cycles::by_name("nedc").map_err(|e| e.to_string())?;
    let t = Toggles::model("V").unwrap_or_default();
    let layout = car.layout(&t, drivetrain::GearMode::Cycle);
    let prepared = rules::Prepared::new(&car, layout.as_ref(), &nedc, &Default::default())
        .map_err(|e| e.to_string())?;
    let horizon_s = 30.0;
    let mut times = Vec::with_capacity(runs);
    for _ in 0..runs {
        let mut c = rules::HorizonDp::new(horizon_s, 6.99e-5);
        let t0 = Instant::now();
        prepared.run(&mut c).map_err(|e| e.to_string())?;
        times.push(t0.elapsed().as_secs_f64());
    }
    let min = times.iter().copied().fold(f64::INFINITY, f64::min);
    say!(
        "horizon DP ({horizon_s} s preview, 100 J) driving a whole NEDC: {:.2} s median, {min:.2} s min ({runs} runs; {:.2} ms a step)",
        median(times),
        min * 1e3 / nedc.n_steps() as f64
    );
    Ok(min)
}

pub fn bench(fine: bool, runs: usize) -> Result<(), String> {
    let runs = runs.max(1);
    sweep_throughput(runs.min(3))?;
    one(100.0, runs)?;
    if let Some(mb) = peak_rss_mb() {
        say!("peak resident memory after the 100 J runs: {mb:.0} MB");
    }
    one_of("prius_ths", 100.0, runs)?;
    if fine {
        one(10.0, 1.max(runs / 5))?;
        if let Some(mb) = peak_rss_mb() {
            say!("peak resident memory after the 10 J runs: {mb:.0} MB");
        }
    }
    crate::cmd_bench_modes::bench(runs)?;
    forward(runs)?;
    full_throttle(runs)?;
    online(runs)?;
    horizon(runs.min(3))?;
    Ok(())
}
