//! Best effort where the car cannot follow the trace: the DP drives such a step at the most
//! engine and motor give, reports it, and changes nothing where the car can follow.

use integration::{car, cycle, spec};

/// A trace with one step no car of this class can follow: +4 m/s in a second at 24 m/s
/// (step 40).
fn too_steep() -> cycles::Cycle {
    let mut v = vec![0.0; 11];
    v.extend((1..=30).map(|i| 0.8 * f64::from(i)));
    v.extend([28.0; 10]);
    let mut down = 28.0;
    while down > 0.0 {
        down = (down - 2.0_f64).max(0.0);
        v.push(down);
    }
    v.extend([0.0; 10]);
    let mut csv = String::from("time_s,speed_m_s\n");
    for (t, s) in v.iter().enumerate() {
        csv.push_str(&format!("{t},{s}\n"));
    }
    let path = std::env::temp_dir().join(format!("too-steep-{}.csv", std::process::id()));
    std::fs::write(&path, csv).unwrap();
    let c = cycles::load(&path, &cycles::LoadOptions::default()).unwrap();
    let _ = std::fs::remove_file(&path);
    c
}

#[test]
fn a_step_beyond_the_car_is_an_error_or_driven_at_its_most() {
    let car = car("civic_ima_mt");
    let c = too_steep();
    let strict = spec("V", 1000.0);
    let err = problem::optimize(&car, &c, &strict)
        .unwrap_err()
        .to_string();
    assert!(err.contains("t = 40 s"), "{err}");
    let lenient = problem::Spec {
        best_effort: true,
        ..strict
    };
    let run = problem::optimize(&car, &c, &lenient).unwrap();
    assert_eq!(run.result.unmet_steps, vec![40]);
    assert!(
        run.result.unmet_energy_j > 10_000.0,
        "{}",
        run.result.unmet_energy_j
    );
    // The unmet step delivers less than it asks, at full load in the gear it chose.
    let p = &run.points[40];
    let asked = p.wheel_w + p.transmission_loss_w;
    assert!(p.shaft_demand_w < asked, "{p:?}");
    let wot = car.engine().max_torque_nm(p.engine_speed_rad_s).unwrap();
    assert!(
        p.engine_torque_nm > 0.75 * wot,
        "{} of {wot}",
        p.engine_torque_nm
    );
    approx::assert_relative_eq!(run.result.soc_start, run.result.soc_end, epsilon = 1e-12);
}

#[test]
fn best_effort_changes_nothing_where_the_car_can_follow() {
    let car = car("civic_ima_mt");
    let strict = spec("V", 1000.0);
    let lenient = problem::Spec {
        best_effort: true,
        ..strict
    };
    let a = problem::optimize(&car, &cycle("nedc"), &strict).unwrap();
    let b = problem::optimize(&car, &cycle("nedc"), &lenient).unwrap();
    assert_eq!(a.result.fuel_g, b.result.fuel_g);
    assert!(b.result.unmet_steps.is_empty() && b.result.unmet_energy_j == 0.0);
}
