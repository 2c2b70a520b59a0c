//! Beyond the thesis: engine on/off and gear as DP states. Fuel against engine starts and
//! against gear shifts as their costs rise (Pareto fronts), and the SOC-dependent battery
//! on the thesis's 100 J grid with the vectorised state-dependent step; the car, cycles,
//! costs and grids are those of `studies/thesis/states.json`.

experiment!(140, "states", states, "Beyond the thesis: engine and gear as DP states");

use super::{cycle, dp_modes, dp_soc_dependent, toggles, Ctx};
use crate::figures::Series;
use crate::plots;
use crate::row::{Row, Section};
use hybrid_ems::{Powertrain, Toggles};
use hybrid_ems::{DpSpec, EngineState, GearMode, GearState, ModeSpec};
use serde::Deserialize;

/// `studies/thesis/states.json`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct States {
    /// The preset.
    vehicle: String,
    /// The model (the start costs run it with the engine off in M and BER, the shift costs
    /// with optimal gears).
    model: String,
    /// The cycles, and those of `--quick`.
    cycles: Vec<String>,
    quick_cycles: Vec<String>,
    /// The costs and grid of the default study, of `--quick` and of `--fine`.
    default: Costs,
    quick: Costs,
    fine: Costs,
    /// The engine state's minimum on and off times, in steps.
    min_on_steps: usize,
    min_off_steps: usize,
    /// Whether the gear state may only move to a neighbouring gear.
    adjacent_only: bool,
    /// The SOC-dependent battery on a fine grid (not under `--quick`).
    soc_dependent: SocDependent,
}

/// The cost points of one setting of [`States`].
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Costs {
    /// The DP grid.
    grid_j: f64,
    /// The engine start costs, rising.
    start_costs_g: Vec<f64>,
    /// The gear shift costs, rising.
    shift_costs_g: Vec<f64>,
}

/// The SOC-dependent run of [`States`].
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SocDependent {
    /// The cycle.
    cycle: String,
    /// The grid.
    grid_j: f64,
    /// The SOCs the battery's costs are computed at.
    soc_nodes: usize,
}

/// Engine and gear as DP states, and the SOC-dependent battery.
pub fn states(ctx: &Ctx<'_>, plan: &States) -> Result<Section, String> {
    // Default 1000 J and 5-6 cost points (a few seconds); --fine: 100 J and more points.
    let costs = if ctx.fine {
        &plan.fine
    } else if ctx.quick {
        &plan.quick
    } else {
        &plan.default
    };
    let (grid_j, starts, shifts) = (costs.grid_j, &costs.start_costs_g, &costs.shift_costs_g);
    let cycles_used = ctx.pick(&plan.cycles, &plan.quick_cycles);
    let mut s = Section {
        what: format!("Engine on/off and gear as DP states (model V; engine off in M and BER for the start cost, optimal gears for the shift cost), start costs {starts:?} g and shift costs {shifts:?} g on {}, {grid_j} J grid{}.", cycles_used.join(" and "), if ctx.fine { "" } else { " (--fine: 100 J and more cost points)" }),
        ..Section::default()
    };
    let car = ctx.car(&plan.vehicle)?;
    let t = toggles(&plan.model)?;
    let (mut start_fronts, mut shift_fronts) = (Vec::new(), Vec::new());
    for name in cycles_used {
        let run = Fronts {
            car: &car,
            cyc: &cycle(name)?,
            name,
            plan,
            t,
            grid_j,
        };
        start_fronts.push(run.starts(starts, &mut s.rows)?);
        shift_fronts.push(run.shifts(shifts, &mut s.rows)?);
    }
    plots::curve(
        ctx.figures_dir,
        "fuel_vs_starts.svg",
        "Fuel against engine starts as the start cost rises (model V + engine off)",
        "engine starts",
        "fuel [l/100 km]",
        start_fronts,
    )?;
    s.figures.push((
        "fuel_vs_starts.svg".into(),
        "Pareto front: fuel against engine starts, start cost beside each point".into(),
    ));
    plots::curve(
        ctx.figures_dir,
        "fuel_vs_shifts.svg",
        "Fuel against gear shifts as the shift cost rises (model V, optimal gears)",
        "gear shifts",
        "fuel [l/100 km]",
        shift_fronts,
    )?;
    s.figures.push((
        "fuel_vs_shifts.svg".into(),
        "Pareto front: fuel against gear shifts, shift cost beside each point".into(),
    ));
    if !ctx.quick {
        soc_dependent(&car, plan, &mut s)?;
    }
    s.notes.push("Starts count engine off -> on between steps; shifts count changes of the held gear (including at standstill, where the gear is held but the clutch is open). At zero cost the counts are those of one of many equally cheap paths.".into());
    Ok(s)
}

/// The cost sweeps of one cycle.
struct Fronts<'a> {
    car: &'a Powertrain,
    cyc: &'a hybrid_ems::Trace,
    name: &'a str,
    plan: &'a States,
    t: Toggles,
    grid_j: f64,
}

impl Fronts<'_> {
    /// Fuel and engine starts at each start cost (the engine off in M and BER).
    fn starts(&self, costs: &[f64], rows: &mut Vec<Row>) -> Result<Series, String> {
        let spec = DpSpec {
            toggles: Toggles {
                engine_off_unloaded: true,
                ..self.t
            },
            grid_j: self.grid_j,
            gear: GearMode::Cycle,
            best_effort: false,
        };
        let (mut pts, mut labels) = (Vec::new(), Vec::new());
        for &c in costs {
            let e = EngineState {
                start_cost_g: c,
                min_on_steps: self.plan.min_on_steps,
                min_off_steps: self.plan.min_off_steps,
            };
            let m = ModeSpec {
                engine: Some(e),
                gear: None,
            };
            let r = dp_modes(self.car, self.cyc, &spec, &m, &self.plan.model)?;
            let id = format!("states/{}/start_cost_{c}g", self.name);
            let fuel = r.run.result().fuel_l_per_100km;
            let n = r.modes.engine_starts as f64;
            rows.push(Row::fuel(&id, fuel));
            rows.push(Row::other(
                format!("{id}/engine_starts"),
                "engine starts",
                "",
                n,
            ));
            pts.push((n, fuel));
            labels.push(format!("{c} g"));
        }
        Ok(Series::samples(self.name, pts).labelled(labels))
    }

    /// Fuel and gear shifts at each shift cost (optimal gears).
    fn shifts(&self, costs: &[f64], rows: &mut Vec<Row>) -> Result<Series, String> {
        let spec = DpSpec {
            toggles: Toggles {
                engine_off_unloaded: false,
                ..self.t
            },
            grid_j: self.grid_j,
            gear: GearMode::Optimal,
            best_effort: false,
        };
        let (mut pts, mut labels) = (Vec::new(), Vec::new());
        for &c in costs {
            let g = GearState {
                shift_cost_g: c,
                adjacent_only: self.plan.adjacent_only,
            };
            let m = ModeSpec {
                engine: None,
                gear: Some(g),
            };
            let r = dp_modes(self.car, self.cyc, &spec, &m, &self.plan.model)?;
            let id = format!("states/{}/shift_cost_{c}g", self.name);
            let fuel = r.run.result().fuel_l_per_100km;
            let n = r.modes.gear_shifts as f64;
            rows.push(Row::fuel(&id, fuel));
            rows.push(Row::other(
                format!("{id}/gear_shifts"),
                "gear shifts",
                "",
                n,
            ));
            pts.push((n, fuel));
            labels.push(format!("{c} g"));
        }
        Ok(Series::samples(self.name, pts).labelled(labels))
    }
}

/// The SOC-dependent battery on the fine grid, solved by the vectorised segmented step.
fn soc_dependent(car: &Powertrain, plan: &States, s: &mut Section) -> Result<(), String> {
    let sd = &plan.soc_dependent;
    let m = plan.model.as_str();
    let spec = DpSpec {
        toggles: toggles(m)?,
        grid_j: sd.grid_j,
        gear: GearMode::Cycle,
        best_effort: false,
    };
    let r = dp_soc_dependent(car, &cycle(&sd.cycle)?, &spec, sd.soc_nodes, m)?;
    s.rows.push(Row::fuel(
        format!("states/{m}/battery_soc_dependent/{:.0}J", sd.grid_j),
        r.result().fuel_l_per_100km,
    ));
    s.notes.push(format!(
        "SOC-dependent battery at {} J ({} SOC nodes): solved in {:.2} s by the vectorised segmented step.",
        sd.grid_j, sd.soc_nodes, r.result().solve_seconds
    ));
    Ok(())
}
