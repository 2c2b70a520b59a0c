//! The convex step kernel on the real problems: the Civic IMA (every model, engine off when
//! unloaded, a free gear, several cycles) and the Prius, solved on the default kernel and
//! on the reference, give the same solution bit for bit; and on the thesis's problem the
//! convex path is the one taken.

use drivetrain::{GearMode, Powertrain, Toggles, VehicleFile};
use problem::Spec;

fn car(name: &str) -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve(name).unwrap()).unwrap()
}

/// Solves on both kernels, asserts the same solution; the convex kernel's stats.
fn both(car: &Powertrain, cycle: &str, spec: &Spec) -> dp::KernelStats {
    let cycle = cycles::by_name(cycle).unwrap();
    let p = problem::build(car, &cycle, spec).unwrap();
    let (fast, stats) = dp::solve_with_kernel(&p.grid, &p.cost, dp::Kernel::default()).unwrap();
    let (reference, _) = dp::solve_with_kernel(&p.grid, &p.cost, dp::Kernel::Reference).unwrap();
    assert_eq!(fast, reference, "{} on {}", car.name(), cycle.name);
    assert_eq!(fast.total_cost.to_bits(), reference.total_cost.to_bits());
    stats
}

fn spec(model: &str, grid_j: f64) -> Spec {
    Spec {
        toggles: Toggles::model(model).unwrap(),
        grid_j,
        ..Spec::default()
    }
}

#[test]
fn civic_ima_models_and_cycles_are_unchanged_by_the_kernel() {
    let civic = car("civic_ima_mt");
    let stats = both(&civic, "nedc", &spec("V", 100.0));
    // The thesis's problem: every step convolved.
    assert_eq!(stats.fast_steps, stats.steps, "{stats:?}");
    for model in ["I", "II", "III", "IV"] {
        both(&civic, "nedc", &spec(model, 250.0));
    }
    for cycle in ["ftp75", "hwfet", "udds"] {
        both(&civic, cycle, &spec("V", 250.0));
    }
    // US06 asks more than the car gives: driven at the most it gives where it must.
    let best_effort = Spec {
        best_effort: true,
        ..spec("V", 250.0)
    };
    both(&civic, "us06", &best_effort);
    let mut off = spec("V", 250.0);
    off.toggles.engine_off_unloaded = true;
    both(&civic, "nedc", &off);
    let free_gear = Spec {
        gear: GearMode::Optimal,
        ..spec("V", 250.0)
    };
    both(&civic, "nedc", &free_gear);
}

#[test]
fn other_layouts_are_unchanged_by_the_kernel() {
    for name in ["prius_ths", "civic_ima_cvt"] {
        both(&car(name), "nedc", &spec("V", 100.0));
    }
}
