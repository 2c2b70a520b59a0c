//! Shared set-up for the integration tests: the Civic IMA (model V) and its cycles.
#![allow(dead_code)]

use drivetrain::{Powertrain, Toggles, VehicleFile};

/// The Civic IMA with the manual gearbox.
pub fn civic() -> Powertrain {
    Powertrain::assemble(VehicleFile::resolve("civic_ima_mt").expect("preset")).expect("assemble")
}

/// Model V, the full IMA.
pub fn model_v() -> Toggles {
    Toggles::model("V").expect("model V")
}

/// A built-in cycle.
pub fn cycle(name: &str) -> cycles::Cycle {
    cycles::by_name(name).expect("built-in cycle")
}

/// The DP optimum of model V on `c` (100 J grid: release builds only).
pub fn dp(car: &Powertrain, c: &cycles::Cycle) -> problem::Run {
    let spec = problem::Spec {
        toggles: model_v(),
        grid_j: 100.0,
        gear: problem::GearMode::Cycle,
        best_effort: false,
    };
    problem::optimize_named(car, c, &spec, "V").expect("DP")
}
