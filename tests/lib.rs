//! Shared helpers for the integration tests: vehicles, cycles and quick DP runs.

use drivetrain::{Powertrain, Toggles, VehicleFile};

/// A preset, assembled.
pub fn car(name: &str) -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve(name).expect("preset loads"))
        .expect("preset assembles")
}

/// A built-in cycle.
pub fn cycle(name: &str) -> cycles::Cycle {
    cycles::by_name(name).expect("built-in cycle")
}

/// A problem spec for a thesis model at a grid step.
pub fn spec(model: &str, grid_j: f64) -> problem::Spec {
    problem::Spec {
        toggles: Toggles::model(model).expect("known model"),
        grid_j,
        gear: problem::GearMode::Cycle,
        best_effort: false,
    }
}

/// Optimal fuel in g of the Civic IMA on NEDC for a model and grid.
pub fn dp_fuel(model: &str, grid_j: f64) -> f64 {
    let run = problem::optimize(&car("civic_ima_mt"), &cycle("nedc"), &spec(model, grid_j))
        .expect("solvable");
    run.result.fuel_g
}
