//! The experiments of the study, one function each, returning rows, figures and CSVs: their
//! list, the settings they share ([`Ctx`]), and the helpers through which they call the
//! lower crates (load a car and a cycle, a model's toggles, a DP run).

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

use crate::request::Event;
use crate::row::{Row, Section};
use drivetrain::{Powertrain, Toggles, VehicleFile};
use problem::{GearMode, Spec};
use std::path::Path;

/// The settings every experiment of a run shares.
pub struct Ctx<'a> {
    /// Reduced study.
    pub quick: bool,
    /// Finer settings (the 10 J grid and more).
    pub fine: bool,
    /// Grid for single runs.
    pub grid_j: f64,
    /// Where figures go (inside the temporary output directory).
    pub figures_dir: &'a Path,
    /// The rows of the experiments run before this one (the uncertainty experiment varies
    /// their thesis numbers); empty for those.
    pub baseline: &'a [Row],
    /// Where the warnings of the vehicles loaded go.
    pub events: &'a (dyn Fn(Event<'_>) + Sync),
}

impl std::fmt::Debug for Ctx<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ctx")
            .field("quick", &self.quick)
            .field("fine", &self.fine)
            .field("grid_j", &self.grid_j)
            .field("figures_dir", &self.figures_dir)
            .finish_non_exhaustive()
    }
}

impl Ctx<'_> {
    /// A preset or vehicle file, assembled; its plausibility warnings go to the caller.
    pub fn car(&self, name: &str) -> Result<Powertrain, String> {
        let v = VehicleFile::resolve(name).map_err(|e| e.to_string())?;
        let (car, warnings) = api::assemble(v, name)?;
        for w in &warnings {
            (self.events)(Event::Warning(&format!("{name}: {w}")));
        }
        Ok(car)
    }
}

/// An experiment: its rows, figures and CSVs from the run's settings.
pub type Run = fn(&Ctx<'_>) -> Result<Section, String>;

/// Every experiment: id, title, runner.
pub const EXPERIMENTS: &[(&str, &str, Run)] = &[
    (
        "3.1",
        "Conventional Jazz and Civic 1.3, manual (table 3.1)",
        conventional_31,
    ),
    (
        "3.2",
        "Engine downsizing: Civic 1.6 (table 3.2)",
        conventional_32,
    ),
    (
        "G.1",
        "Conventional cars with CVT (table G.1)",
        conventional_g1,
    ),
    ("traction", "Traction energy of the Civic (§5.6)", traction),
    ("5.4", "Grid step, model I (table 5.4)", grid_54),
    (
        "5.5",
        "Influence of the components, models I–V (table 5.5)",
        components_55,
    ),
    (
        "5.7",
        "Constant efficiency of battery + motor, model VI (figure 5.7)",
        eta_s_57,
    ),
    (
        "5.6",
        "Hybrid modes, models VII–XI, and FTP-75 (tables 5.2, 5.6)",
        modes_56,
    ),
    (
        "6.3",
        "Engine off in motor-only and braking modes (§6.3)",
        engine_off_63,
    ),
    ("G.2", "CVT hybrid, DP (table G.2)", cvt_g2),
    ("G.3", "CVT hybrid without BER (table G.3)", cvt_g3),
    ("grid", "Grid convergence, model V", grid_series),
    ("beyond", "Beyond the thesis: optimal gears", beyond),
    (
        "states",
        "Beyond the thesis: engine and gear as DP states",
        states,
    ),
    ("robustness", "DP optimum on other cycles", robustness_dp),
    (
        "6.1",
        "Power-split rule-based controller (§6.1)",
        power_split_61,
    ),
    (
        "6.2",
        "Torque-split rules derived from DP (§6.2) and their robustness",
        torque_split_62,
    ),
    (
        "F.ths",
        "The Toyota Prius power split (Appendix F): DP, THS baseline, E-CVT efficiency",
        prius,
    ),
    (
        "F.table3",
        "Appendix F's cross-technology exchange (Table 3): fuel steps 1–6 and 0–100 km/h",
        table3,
    ),
    (
        "sizing",
        "Component sizing: motor power x battery modules (DP, NEDC)",
        sizing,
    ),
    (
        "strategies",
        "Strategy comparison: DP, PMP, ECMS, A-ECMS and rules on six cycles",
        strategies,
    ),
    (
        UNCERTAINTY,
        "What each unknown of the thesis does to each of its numbers",
        uncertainty,
    ),
];

/// The experiment that runs after the others, on their rows.
pub const UNCERTAINTY: &str = "uncertainty";

/// The experiments `--only` names (all without it); an empty or unknown selection is an error.
pub fn select(
    only: Option<&str>,
    option: &str,
) -> Result<Vec<&'static (&'static str, &'static str, Run)>, String> {
    let known = || {
        EXPERIMENTS
            .iter()
            .map(|(e, _, _)| *e)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some(only) = only else {
        return Ok(EXPERIMENTS.iter().collect());
    };
    let wanted: Vec<&str> = only
        .split(',')
        .map(str::trim)
        .filter(|x| !x.is_empty())
        .collect();
    if wanted.is_empty() {
        return Err(format!(
            "{option} `{only}` names no experiment (known: {})",
            known()
        ));
    }
    // A chapter's letter names all of its experiments: `F` is `F.ths` and `F.table3`.
    let picks = |w: &str, e: &str| e == w || e.strip_prefix(w).is_some_and(|r| r.starts_with('.'));
    if let Some(id) = wanted
        .iter()
        .find(|id| !EXPERIMENTS.iter().any(|(e, _, _)| picks(id, e)))
    {
        return Err(format!(
            "{option}: unknown experiment `{id}` (known: {})",
            known()
        ));
    }
    Ok(EXPERIMENTS
        .iter()
        .filter(|(id, _, _)| wanted.iter().any(|w| picks(w, id)))
        .collect())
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

/// Every experiment of the study in report order: (id, title).
pub fn list() -> Vec<(&'static str, &'static str)> {
    EXPERIMENTS
        .iter()
        .map(|(id, title, _)| (*id, *title))
        .collect()
}
