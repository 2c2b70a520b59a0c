//! The energy-management problem: the cost of every battery-power control at every step of a
//! cycle, built from the drivetrain's operating-point query, for the generic DP solver.
//!
//! State: battery energy on a grid of `grid_j` joules between the SOC window's ends. Control:
//! the battery's internal power `P_s` in steps of `grid_j / 1 s`, so each control moves the
//! state by a whole number of cells (thesis §4.3, Appendix H). Cost: fuel in grams over the
//! step; infeasible controls cost +∞.
//!
//! ```no_run
//! use drivetrain::{Powertrain, Toggles, VehicleFile};
//! let car = Powertrain::assemble(VehicleFile::resolve("civic_ima_mt").unwrap()).unwrap();
//! let nedc = cycles::by_name("nedc").unwrap();
//! let spec = problem::Spec { toggles: Toggles::model("V").unwrap(), ..problem::Spec::default() };
//! let run = problem::optimize(&car, &nedc, &spec).unwrap();
//! println!("{:.2} l/100 km", run.result.fuel_l_per_100km);
//! ```

mod build;
mod modes;
mod modes_run;
mod optimize;
mod size;
mod soc;

pub use build::{build, build_on, Choice, EmsProblem, GearMode, ProblemError, Spec};
pub use modes::{
    EngineState, GearState, ModeSet, ModeSpec, DEFAULT_SHIFT_COST_G, DEFAULT_START_IDLE_S,
    MAX_MODES,
};
pub use modes_run::{optimize_modes, ModeRun, ModeSummary};
pub use optimize::{
    optimize, optimize_named, optimize_with_progress, reconstruct, DpResult, GridInfo,
    OptimizeError, Run,
};
pub use size::{
    grid_size, mode_grid_size, refuse_too_big, soc_dependent_size, GridSize, MAX_GRID_BYTES,
};
pub use soc::{optimize_soc_dependent, SocDependentCost};
