//! What every experiment shares: the settings of the run, its data file, and the helpers
//! through which the experiments call the project's library, `hybrid_ems` (load a car and a
//! cycle, a model's toggles, a DP run, a rule-based controller's run).

use crate::request::Event;
use crate::row::Row;
use crate::thesis::Data;
use hybrid_ems::{
    AccelRun, AccelSettings, Controller, DpRun, DpSpec, EngineSpeed, GearMode, ModeSpec, ModesRun,
    OperatingPoint, Powertrain, RuleRun, SimOptions, SimResult, SteadyCurve, Toggles, Trace,
};
use serde_json::{Map, Value};
use std::path::Path;

/// The settings an experiment runs with.
#[derive(Clone, Copy)]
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
    /// The experiment's file of `studies/thesis/`.
    pub data: &'a Data,
}

impl std::fmt::Debug for Ctx<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ctx")
            .field("quick", &self.quick)
            .field("fine", &self.fine)
            .field("grid_j", &self.grid_j)
            .field("figures_dir", &self.figures_dir)
            .field("data", &self.data.file)
            .finish_non_exhaustive()
    }
}

impl Ctx<'_> {
    /// A preset or vehicle file, assembled; its plausibility warnings go to the caller.
    pub fn car(&self, name: &str) -> Result<Powertrain, String> {
        let v = hybrid_ems::Vehicle::load(name).map_err(|e| e.to_string())?;
        for w in v.warnings() {
            (self.events)(Event::Warning(&format!("{name}: {w}")));
        }
        v.into_powertrain().map_err(|e| e.to_string())
    }

    /// The published number compared with `id`, for a figure that shows it.
    pub fn thesis(&self, id: &str) -> Result<f64, String> {
        self.data.value(id)
    }

    /// `full` normally, `quick` under `--quick` (a list of cycles, grids, ...).
    pub fn pick<'v, T>(&self, full: &'v [T], quick: &'v [T]) -> &'v [T] {
        if self.quick {
            quick
        } else {
            full
        }
    }
}

/// A built-in cycle (or a cycle file).
pub fn cycle(name: &str) -> Result<Trace, String> {
    hybrid_ems::Cycle::load(name)
        .map(hybrid_ems::Cycle::into_trace)
        .map_err(|e| e.to_string())
}

/// A backward run of `car` on `cyc` under `t` (the conventional cars, the traction energy),
/// with its per-step points.
pub fn backward(
    car: &Powertrain,
    cyc: &Trace,
    t: &Toggles,
) -> Result<(SimResult, Vec<OperatingPoint>), String> {
    hybrid_ems::simulate_conventional(car, cyc, t).map_err(|e| e.to_string())
}

/// The fuel in l/100 km of the phase `name` of a [`backward`] run (a phase the cycle
/// does not have is an error: the name comes from a data file).
pub fn phase_fuel(r: &SimResult, cycle: &str, name: &str) -> Result<f64, String> {
    r.phases
        .get(name)
        .map(|p| p.fuel_l_per_100km)
        .ok_or_else(|| format!("cycle {cycle} has no phase `{name}`"))
}

/// The switches of a thesis model (I–XI, `IV+drag`, ...).
pub fn toggles(model: &str) -> Result<Toggles, String> {
    Toggles::model(model).ok_or_else(|| format!("unknown model {model}"))
}

/// The switches of `model` with those `set` names changed (`{"engine_off_unloaded": true}`);
/// a switch the model does not have is an error.
pub fn toggles_set(model: &str, set: &Map<String, Value>) -> Result<Toggles, String> {
    let mut v = serde_json::to_value(toggles(model)?).map_err(|e| e.to_string())?;
    for (k, x) in set {
        match v.get_mut(k) {
            Some(slot) => *slot = x.clone(),
            None => return Err(format!("model {model}: no switch `{k}`")),
        }
    }
    serde_json::from_value(v).map_err(|e| format!("model {model}: {e}"))
}

/// The DP optimum of `car` on `cyc` under `t` (gears as the cycle prescribes).
pub fn dp(
    car: &Powertrain,
    cyc: &Trace,
    t: Toggles,
    grid_j: f64,
    label: &str,
) -> Result<DpRun, String> {
    dp_with(car, cyc, t, grid_j, label, false)
}

/// [`dp`], optionally best effort where the car cannot follow the trace.
pub fn dp_with(
    car: &Powertrain,
    cyc: &Trace,
    t: Toggles,
    grid_j: f64,
    label: &str,
    best_effort: bool,
) -> Result<DpRun, String> {
    let spec = DpSpec {
        toggles: t,
        grid_j,
        gear: GearMode::Cycle,
        best_effort,
    };
    hybrid_ems::dp_on(car, cyc, &spec, label).map_err(|e| format!("model {label}: {e}"))
}

/// The DP optimum of `car` on `cyc` as `spec` says (gears, grid, best effort).
pub fn dp_spec(car: &Powertrain, cyc: &Trace, spec: &DpSpec, label: &str) -> Result<DpRun, String> {
    hybrid_ems::dp_on(car, cyc, spec, label).map_err(|e| e.to_string())
}

/// The DP optimum with the battery's SOC dependence inside the DP (its costs at `nodes`
/// SOCs from 0.3 to 0.8).
pub fn dp_soc_dependent(
    car: &Powertrain,
    cyc: &Trace,
    spec: &DpSpec,
    nodes: usize,
    label: &str,
) -> Result<DpRun, String> {
    hybrid_ems::dp_soc_dependent_on(car, cyc, spec, nodes, label).map_err(|e| e.to_string())
}

/// The DP optimum with the engine (and gear) as DP states, as `modes` says.
pub fn dp_modes(
    car: &Powertrain,
    cyc: &Trace,
    spec: &DpSpec,
    modes: &ModeSpec,
    label: &str,
) -> Result<ModesRun, String> {
    hybrid_ems::dp_modes_on(car, cyc, spec, modes, label).map_err(|e| e.to_string())
}

/// A full-throttle run of `car` from standstill.
pub fn accelerate(car: &Powertrain, settings: &AccelSettings) -> Result<AccelRun, String> {
    hybrid_ems::accelerate_on(car, settings).map_err(|e| e.to_string())
}

/// The steady-speed efficiency curve of `car` (the E-CVT's figure), the engine's speed as
/// `speed` says.
pub fn steady_curve(car: &Powertrain, speed: EngineSpeed) -> SteadyCurve {
    hybrid_ems::steady_curve(car, speed)
}

/// A built-in controller by name (or a controller file).
pub fn named(name: &str) -> Result<Controller, String> {
    Controller::load(name).map_err(|e| e.to_string())
}

/// A forward run of a fresh copy of `controller` (its state starts anew each run) over
/// `repeat` copies of the cycle.
pub fn rule_run(
    car: &Powertrain,
    cyc: &Trace,
    controller: &Controller,
    t: &Toggles,
    repeat: usize,
) -> Result<RuleRun, String> {
    rule_run_with(car, cyc, controller, t, repeat, false)
}

/// [`rule_run`], optionally best effort where the car cannot follow the trace.
pub fn rule_run_with(
    car: &Powertrain,
    cyc: &Trace,
    controller: &Controller,
    t: &Toggles,
    repeat: usize,
    best_effort: bool,
) -> Result<RuleRun, String> {
    let opts = SimOptions {
        repeat,
        soc0: None,
        best_effort,
    };
    hybrid_ems::simulate_rules(car, cyc, controller, t, &opts).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_model_with_switches_set_is_the_model_with_those_fields_changed() {
        let set = serde_json::json!({"engine_off_unloaded": true, "transmission_losses": false});
        let t = toggles_set("V", set.as_object().unwrap()).unwrap();
        let want = Toggles {
            engine_off_unloaded: true,
            transmission_losses: false,
            ..toggles("V").unwrap()
        };
        assert_eq!(t, want);
        let bad = serde_json::json!({"engine_of_unloaded": true});
        let e = toggles_set("V", bad.as_object().unwrap()).unwrap_err();
        assert!(e.contains("no switch `engine_of_unloaded`"), "{e}");
        let wrong = serde_json::json!({"ber": 3});
        assert!(toggles_set("V", wrong.as_object().unwrap()).is_err());
        assert!(toggles("XII").unwrap_err().contains("unknown model XII"));
    }
}
