//! `cargo xtask bench`: the optimiser's speed and memory on the thesis's problem, as text or
//! (`--json`) one object of figures with the settings that made them (`report`).

mod dp;
mod modes;
mod report;

use drivetrain::Toggles;
use hybrid_ems::bench::{cycles, drivetrain, load, performance, rules, sweep};
use report::Report;
use serde_json::{json, Map, Value};
use std::time::Instant;

/// The median (NaN of nothing).
pub fn median(mut v: Vec<f64>) -> f64 {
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

/// The forward simulation of NEDC under the thesis's power split: on a prepared cycle (step
/// demands computed once, as the derivation reuses them) and one-shot (all included).
fn forward(r: &Report, runs: usize) -> Result<(), String> {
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
    r.line(&format!(
        "forward simulation of NEDC (power split): {:.3} ms median on a prepared cycle ({:.0} ns/step), {:.3} ms one-shot incl. step demands and charging optimum ({n} runs)",
        median(loop_s.clone()) * 1e3,
        median(loop_s) * 1e9 / nedc.n_steps() as f64,
        median(once_s) * 1e3
    ));
    Ok(())
}

/// Full-throttle runs to 45 m/s (crates/performance) of the cars the paper compares.
fn full_throttle(r: &Report, runs: usize) -> Result<(), String> {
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
            let run = performance::accelerate(&car, &s).map_err(|e| e.to_string())?;
            t.push(t0.elapsed().as_secs_f64());
            steps = run.steps.len();
        }
        r.line(&format!(
            "full-throttle run of {name} to {} m/s: {:.1} ms median ({steps} steps of {} s, {runs} runs)",
            s.top_speed_m_s,
            median(t) * 1e3,
            s.dt_s
        ));
    }
    Ok(())
}

/// What the sweep entry runs (also in the settings).
const SWEEP_DESIGNS: &str =
    "100 designs (motor 5-9.5 kW x 20-38 modules) x NEDC, DP model V at 100 J";

/// 100 designs (motor 5–9.5 kW × 20–38 modules, every one valid) × NEDC, DP model V at
/// 100 J, on every core: the sweep's throughput. The machine may be shared, so the minimum
/// over runs is the figure (`sweep_100_designs_s`).
fn sweep_throughput(r: &mut Report, runs: usize) -> Result<(), String> {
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
    r.line(&format!(
        "sweep: {n} designs x NEDC, DP model V at 100 J on {cores} cores: min {best:.2} s, median {:.2} s over {runs} runs; {:.2} designs per core-second ({:.3} core-s per design)",
        median(walls.clone()),
        n as f64 / (best * cores as f64),
        best * cores as f64 / n as f64
    ));
    r.set("sweep_100_designs_s", best);
    r.set("sweep_core_s_per_design", best * cores as f64 / n as f64);
    Ok(())
}

/// The online controllers deciding a whole NEDC on a prepared cycle (step models built once,
/// as in a car whose models are compiled in): the target is 4 ms a cycle for ECMS and
/// A-ECMS (issue 28), 20 ms for the rules. Records `{key}_nedc_ms` (the minimum over the
/// runs) of each: `ecms`, `a_ecms`, `honda_ima`, `torque_split`.
fn online(r: &mut Report, runs: usize) -> Result<(), String> {
    let car = load("civic_ima_mt")?;
    let nedc = cycles::by_name("nedc").map_err(|e| e.to_string())?;
    let t = Toggles::model("V").unwrap_or_default();
    let layout = car.layout(&t, drivetrain::GearMode::Cycle);
    let prepared = rules::Prepared::new(&car, layout.as_ref(), &nedc, &Default::default())
        .map_err(|e| e.to_string())?;
    let s = NEDC_COSTATE_G_PER_J;
    let controllers: [(&str, &str, Box<dyn rules::Controller>); 4] = [
        (
            "ECMS",
            "ecms",
            Box::new(rules::Ecms {
                equivalence_g_per_j: s,
            }),
        ),
        ("A-ECMS", "a_ecms", Box::new(rules::AEcms::new(s))),
        (
            "Honda IMA",
            "honda_ima",
            Box::new(rules::HondaIma::default()),
        ),
        (
            "torque split",
            "torque_split",
            Box::new(rules::TorqueSplit::default()),
        ),
    ];
    let n = runs * 5;
    for (name, key, c) in controllers {
        let target_ms = if name.contains("ECMS") { 4 } else { 20 };
        let mut times = Vec::with_capacity(n);
        for _ in 0..n {
            let mut c = c.clone();
            let t0 = Instant::now();
            prepared.run(c.as_mut()).map_err(|e| e.to_string())?;
            times.push(t0.elapsed().as_secs_f64());
        }
        let min = times.iter().copied().fold(f64::INFINITY, f64::min);
        r.line(&format!(
            "online controller {name} deciding a whole NEDC: {:.2} ms median, {:.2} ms min ({n} runs; target {target_ms} ms)",
            median(times) * 1e3,
            min * 1e3
        ));
        r.set(&format!("{key}_nedc_ms"), min * 1e3);
    }
    Ok(())
}

/// The NEDC costate of the 100 J DP (`derive --kind ecms`), g/J: the online entries' `s₀`.
const NEDC_COSTATE_G_PER_J: f64 = 6.99e-5;

/// The preview of the horizon DP's entry (s).
const HORIZON_S: f64 = 30.0;

/// The receding-horizon DP (`horizon_dp`, 30 s preview on the DP's 100 J grid) driving a
/// whole NEDC forward, a DP of the window ahead at every step: the seconds a cycle (min over
/// the runs, `horizon_dp_30s_nedc_s`) and what one step costs (`horizon_dp_30s_step_ms`).
fn horizon(r: &mut Report, runs: usize) -> Result<(), String> {
    let car = load("civic_ima_mt")?;
    let nedc = cycles::by_name("nedc").map_err(|e| e.to_string())?;
    let t = Toggles::model("V").unwrap_or_default();
    let layout = car.layout(&t, drivetrain::GearMode::Cycle);
    let prepared = rules::Prepared::new(&car, layout.as_ref(), &nedc, &Default::default())
        .map_err(|e| e.to_string())?;
    let mut times = Vec::with_capacity(runs);
    for _ in 0..runs {
        let mut c = rules::HorizonDp::new(HORIZON_S, NEDC_COSTATE_G_PER_J);
        let t0 = Instant::now();
        prepared.run(&mut c).map_err(|e| e.to_string())?;
        times.push(t0.elapsed().as_secs_f64());
    }
    let min = times.iter().copied().fold(f64::INFINITY, f64::min);
    let step_ms = min * 1e3 / nedc.n_steps() as f64;
    r.line(&format!(
        "horizon DP ({HORIZON_S} s preview, 100 J) driving a whole NEDC: {:.2} s median, {min:.2} s min ({runs} runs; {step_ms:.2} ms a step)",
        median(times),
    ));
    r.set("horizon_dp_30s_nedc_s", min);
    r.set("horizon_dp_30s_step_ms", step_ms);
    Ok(())
}

/// What made the figures, beside the machine facts [`Report::finish`] adds.
fn settings(fine: bool, runs: usize) -> Map<String, Value> {
    let mut grids = vec![json!({"vehicle": "civic_ima_mt", "grid_j": 100, "runs": runs})];
    grids.push(json!({"vehicle": "prius_ths", "grid_j": 100, "runs": runs}));
    if fine {
        grids.push(json!({"vehicle": "civic_ima_mt", "grid_j": 10, "runs": fine_runs(runs)}));
    }
    let s = json!({
        "command": format!("cargo xtask bench{} --runs {runs} --json", if fine { " --fine" } else { "" }),
        "cycle": hybrid_ems::Cycle::load("nedc").map(|c| c.source().clone()).ok(),
        "model": "V",
        "gear": "cycle",
        "dp": grids,
        "sweep": {"designs": SWEEP_DESIGNS, "runs": runs.min(3)},
        "online": {"vehicle": "civic_ima_mt", "equivalence_g_per_j": NEDC_COSTATE_G_PER_J, "runs": runs * 5},
        "horizon_dp": {"vehicle": "civic_ima_mt", "horizon_s": HORIZON_S, "grid_j": 100, "runs": horizon_runs(runs)},
        "statistic": "seconds are the minimum over the runs (the machine may be shared); the \
                      reference kernel is timed in the same runs, alternating with the convex one",
    });
    match s {
        Value::Object(m) => m,
        _ => Map::new(),
    }
}

fn fine_runs(runs: usize) -> usize {
    1.max(runs / 5)
}

/// Runs of the horizon DP's entry: at most 3 (a run takes seconds).
fn horizon_runs(runs: usize) -> usize {
    runs.clamp(1, 3)
}

pub fn bench(fine: bool, runs: usize, json: bool) -> Result<(), String> {
    let runs = runs.max(1);
    let mut r = Report::new(json);
    sweep_throughput(&mut r, runs.min(3))?;
    dp::entry(&mut r, "civic_ima_mt", 100.0, runs, "dp_100j")?;
    if let Some(mb) = peak_rss_mb() {
        r.line(&format!(
            "peak resident memory after the 100 J runs: {mb:.0} MB"
        ));
        r.set("peak_rss_after_100j_mb", mb);
    }
    dp::entry(&mut r, "prius_ths", 100.0, runs, "prius_100j")?;
    if fine {
        dp::entry(&mut r, "civic_ima_mt", 10.0, fine_runs(runs), "dp_10j")?;
        if let Some(mb) = peak_rss_mb() {
            r.line(&format!(
                "peak resident memory after the 10 J runs: {mb:.0} MB"
            ));
            r.set("peak_rss_after_10j_mb", mb);
        }
    }
    modes::bench(&mut r, runs)?;
    forward(&r, runs)?;
    full_throttle(&r, runs)?;
    online(&mut r, runs)?;
    horizon(&mut r, horizon_runs(runs))?;
    r.finish(settings(fine, runs))
}
