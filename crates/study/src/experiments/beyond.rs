//! Beyond the thesis: optimal gears, the engine off, and the SOC-dependent battery; the car,
//! cycle, model and grids are those of `studies/thesis/beyond.json`.

experiment!(130, "beyond", beyond, "Beyond the thesis: optimal gears");

use super::{cycle, dp_soc_dependent, dp_spec, toggles, Ctx};
use crate::row::{Row, Section, WALL_CLOCK_S};
use hybrid_ems::Toggles;
use hybrid_ems::{DpSpec, GearMode};
use serde::Deserialize;

/// `studies/thesis/beyond.json`: the car and model of the runs beyond the thesis.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Beyond {
    /// The preset.
    vehicle: String,
    /// The cycle.
    cycle: String,
    /// The model.
    model: String,
    /// The grid of the SOC-dependent battery's pair of runs (slower), and under `--quick`.
    soc_grid_j: f64,
    quick_soc_grid_j: f64,
    /// The SOCs (0.3 to 0.8) the SOC-dependent battery's costs are computed at.
    soc_nodes: usize,
}

/// Optimal gears, with the engine off too, and the SOC-dependent battery.
pub fn beyond(ctx: &Ctx<'_>, plan: &Beyond) -> Result<Section, String> {
    let mut s = Section { what: "Beyond the thesis: the gear chosen per step and control for the lowest fuel (no shift cost), against the prescribed gears; both together with the engine switched off when unloaded; and the battery's SOC dependence kept inside the DP.".into(), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    let m = plan.model.as_str();
    let t = toggles(m)?;
    let run = |t: Toggles, gear| {
        let spec = DpSpec {
            toggles: t,
            grid_j: ctx.grid_j,
            gear,
            best_effort: false,
        };
        dp_spec(&car, &cyc, &spec, m)
    };
    let opt = run(t, GearMode::Optimal)?;
    s.rows.push(Row::fuel(
        format!("beyond/{m}/optimal_gears"),
        opt.result().fuel_l_per_100km,
    ));
    let both = run(
        Toggles {
            engine_off_unloaded: true,
            ..t
        },
        GearMode::Optimal,
    )?;
    s.rows.push(Row::fuel(
        format!("beyond/{m}/optimal_gears_engine_off"),
        both.result().fuel_l_per_100km,
    ));
    // The thesis held the battery at SOC 0.5 inside the DP (§2.4.3); here V_oc and R follow
    // the state's own SOC. The state-dependent solve is slower, so both run on a coarser grid.
    let g = if ctx.quick {
        plan.quick_soc_grid_j
    } else {
        plan.soc_grid_j
    };
    let spec = DpSpec {
        toggles: t,
        grid_j: g,
        gear: GearMode::Cycle,
        best_effort: false,
    };
    let n = plan.soc_nodes;
    let fixed = dp_spec(&car, &cyc, &spec, m)?;
    let varying = dp_soc_dependent(&car, &cyc, &spec, n, m)?;
    s.rows.push(Row::fuel(
        format!("beyond/{m}/battery_at_soc_0.5/{g:.0}J"),
        fixed.result().fuel_l_per_100km,
    ));
    s.rows.push(Row::fuel(
        format!("beyond/{m}/battery_soc_dependent/{g:.0}J"),
        varying.result().fuel_l_per_100km,
    ));
    s.rows.push(Row::other(
        format!("beyond/{m}/battery_soc_dependent/{g:.0}J/solve_seconds"),
        "solve time",
        WALL_CLOCK_S,
        varying.result().solve_seconds,
    ));
    s.notes.push(format!(
        "SOC-dependent battery: costs at {n} SOCs from 0.3 to 0.8, linear in between, solved by the state-dependent DP ({g} J grid, {:.1} s); the fuel given is the path's at its exact SOCs. The thesis's SOC-independence assumption moves the optimum by {:+.3} %.",
        varying.result().solve_seconds,
        (varying.result().fuel_g / fixed.result().fuel_g - 1.0) * 100.0
    ));
    Ok(s)
}
