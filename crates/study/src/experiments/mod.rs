//! The experiments of the study, one function each, returning rows, figures and CSVs.

mod appendix_f;
mod beyond;
mod conventional;
mod dp_models;
mod prius;
mod rules_based;
mod sizing;
mod states;
mod strategies;
mod uncertainty;

pub use appendix_f::table3;
pub use beyond::{beyond, grid_series};
pub use conventional::{conventional_31, conventional_32, conventional_g1, traction};
pub use dp_models::{components_55, cvt_g2, cvt_g3, engine_off_63, eta_s_57, grid_54, modes_56};
pub use prius::prius;
pub use rules_based::{power_split_61, robustness_dp, torque_split_62};
pub use sizing::sizing;
pub use states::states;
pub use strategies::strategies;
pub use uncertainty::uncertainty;

use dp_models::cvt_toggles;
use rules_based::{named, rule_run};

use drivetrain::{Powertrain, Toggles};
use problem::{GearMode, Spec};

pub(super) fn car(name: &str) -> Result<Powertrain, String> {
    crate::cmd_basic::load(name)
}

pub(super) fn cycle(name: &str) -> Result<cycles::Cycle, String> {
    cycles::resolve(name).map_err(|e| e.to_string())
}

pub(super) fn toggles(model: &str) -> Result<Toggles, String> {
    Toggles::model(model).ok_or_else(|| format!("unknown model {model}"))
}

pub(super) fn dp(
    car: &Powertrain,
    cyc: &cycles::Cycle,
    t: Toggles,
    grid_j: f64,
    label: &str,
) -> Result<problem::Run, String> {
    dp_with(car, cyc, t, grid_j, label, false)
}

/// [`dp`], optionally best effort where the car cannot follow the trace.
pub(super) fn dp_with(
    car: &Powertrain,
    cyc: &cycles::Cycle,
    t: Toggles,
    grid_j: f64,
    label: &str,
    best_effort: bool,
) -> Result<problem::Run, String> {
    let spec = Spec {
        toggles: t,
        grid_j,
        gear: GearMode::Cycle,
        best_effort,
    };
    problem::optimize_named(car, cyc, &spec, label).map_err(|e| format!("model {label}: {e}"))
}
