//! The optimum is a real optimum: consistent with its own path, never worse than a feasible
//! alternative, and the same whatever the thread count.

use approx::assert_relative_eq;
use integration::{car, cycle, spec};

#[test]
fn optimum_matches_its_reconstructed_path_and_holds_the_soc() {
    let car = car("civic_ima_mt");
    let s = spec("V", 1000.0);
    let run = problem::optimize(&car, &cycle("nedc"), &s).unwrap();
    let summed: f64 = run.points.iter().map(|p| p.fuel_g_s).sum();
    assert_relative_eq!(summed, run.result.fuel_g, max_relative = 1e-9);
    let along: f64 = run
        .solution
        .controls
        .iter()
        .enumerate()
        .map(|(k, j)| run.problem.cost.get(k, *j))
        .sum();
    assert_relative_eq!(along, run.result.fuel_g, max_relative = 1e-12);
    assert_relative_eq!(run.result.soc_start, run.result.soc_end, epsilon = 1e-12);
    let b = car.battery().unwrap();
    assert!(run
        .soc
        .iter()
        .all(|s| *s >= b.soc_min - 1e-12 && *s <= b.soc_max + 1e-12));
    // Each step's internal power is the control the solver chose.
    for (k, p) in run.points.iter().enumerate() {
        assert_relative_eq!(
            p.battery_internal_w,
            run.problem.controls_w[run.solution.controls[k]]
        );
    }
}

#[test]
fn optimum_is_no_worse_than_leaving_the_battery_alone() {
    let car = car("civic_ima_mt");
    let s = spec("V", 1000.0);
    let problem = problem::build(&car, &cycle("nedc"), &s).unwrap();
    let zero = problem.controls_w.iter().position(|w| *w == 0.0).unwrap();
    let idle_battery: f64 = (0..problem.cost.n_steps())
        .map(|k| problem.cost.get(k, zero))
        .sum();
    assert!(
        idle_battery.is_finite(),
        "P_s = 0 everywhere is feasible in model V"
    );
    let sol = dp::solve(&problem.grid, &problem.cost).unwrap();
    assert!(
        sol.total_cost < idle_battery * 0.95,
        "DP {} vs battery idle {}",
        sol.total_cost,
        idle_battery
    );
}

#[test]
fn same_bits_with_one_or_two_threads() {
    let car = car("civic_ima_mt");
    let s = spec("IV", 500.0);
    let solve = |n: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap();
        pool.install(|| problem::optimize(&car, &cycle("nedc"), &s).unwrap())
    };
    let (a, b) = (solve(1), solve(2));
    assert_eq!(a.result.fuel_g.to_bits(), b.result.fuel_g.to_bits());
    assert_eq!(a.solution.controls, b.solution.controls);
    assert_eq!(
        a.problem.cost.as_slice().len(),
        b.problem.cost.as_slice().len()
    );
    assert!(a
        .problem
        .cost
        .as_slice()
        .iter()
        .zip(b.problem.cost.as_slice())
        .all(|(x, y)| x.to_bits() == y.to_bits()));
}

#[test]
fn a_conventional_car_is_not_an_optimisation_problem() {
    let err = problem::build(
        &car("civic_1.3_conventional"),
        &cycle("nedc"),
        &spec("V", 100.0),
    )
    .unwrap_err();
    assert!(err.to_string().contains("nothing to optimise"), "{err}");
}

#[test]
fn nonsense_settings_are_errors() {
    let car = car("civic_ima_mt");
    let mut s = spec("V", 0.0);
    assert!(problem::build(&car, &cycle("nedc"), &s).is_err());
    s.grid_j = 100.0;
    s.toggles.constant_eta_s = Some(1.5);
    let err = problem::build(&car, &cycle("nedc"), &s).unwrap_err();
    assert!(err.to_string().contains("eta_s"), "{err}");
}

#[test]
fn soc_dependent_dp_equals_the_plain_one_when_the_battery_does_not_depend_on_soc() {
    // The Civic with its battery tables flattened to their SOC-0.5 values.
    let mut v: serde_json::Value = serde_json::from_str(
        drivetrain::PRESETS
            .iter()
            .find(|(n, _)| *n == "civic_ima_mt")
            .unwrap()
            .1,
    )
    .unwrap();
    let b = &mut v["battery"];
    let soc: Vec<f64> = b["soc_breakpoints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let mid = soc.iter().position(|s| (*s - 0.5).abs() < 1e-12).unwrap();
    for key in [
        "open_circuit_voltage_v",
        "discharge_resistance_ohm",
        "charge_resistance_ohm",
    ] {
        let at = b[key][mid].as_f64().unwrap();
        b[key] = serde_json::json!(vec![at; soc.len()]);
    }
    let car = drivetrain::Powertrain::assemble(
        drivetrain::VehicleFile::from_json("flat", &v.to_string()).unwrap(),
    )
    .unwrap();
    let s = spec("V", 1000.0);
    let plain = problem::optimize(&car, &cycle("nedc"), &s).unwrap();
    let dependent = problem::optimize_soc_dependent(&car, &cycle("nedc"), &s, 4, "V").unwrap();
    assert_relative_eq!(
        plain.result.fuel_g,
        dependent.result.fuel_g,
        max_relative = 1e-9
    );
    // With the real tables the result moves, and stays a valid path in the window.
    let real = integration::car("civic_ima_mt");
    let r = problem::optimize_soc_dependent(&real, &cycle("nedc"), &s, 6, "V").unwrap();
    assert!(r
        .soc
        .iter()
        .all(|x| (0.3 - 1e-12..=0.8 + 1e-12).contains(x)));
    assert_relative_eq!(r.result.soc_start, r.result.soc_end, epsilon = 1e-12);
    assert!(r.points.iter().all(|p| p.fuel_g_s.is_finite()));
    let at_half = problem::optimize(&real, &cycle("nedc"), &s).unwrap();
    assert_ne!(
        r.result.fuel_g.to_bits(),
        at_half.result.fuel_g.to_bits(),
        "the SOC must reach the battery model"
    );
}
