//! The grid-convergence series and what goes past the thesis.

use super::Ctx;
use super::{cycle, dp, toggles};
use crate::figures::Series;
use crate::plots;
use crate::row::{Row, Section};
use drivetrain::Toggles;
use problem::{GearMode, Spec};

pub fn grid_series(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: "Model V on NEDC at grid steps from 1000 J down (each coarser grid a subset of the finer ones where the steps divide).".into(), ..Section::default() };
    let car = ctx.car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    let mut grids = if ctx.quick {
        vec![1000.0, 500.0]
    } else {
        vec![1000.0, 500.0, 200.0, 100.0, 50.0]
    };
    if ctx.fine {
        grids.push(10.0);
    }
    let mut pts = Vec::new();
    for g in grids {
        let r = dp(&car, &nedc, toggles("V")?, g, "V")?;
        s.rows.push(Row::fuel(
            format!("grid/{g:.0}J"),
            r.result.fuel_l_per_100km,
            None,
        ));
        s.rows.push(Row::other(
            format!("grid/{g:.0}J/solve_seconds"),
            "solve time",
            crate::row::WALL_CLOCK_S,
            r.result.solve_seconds,
            None,
        ));
        pts.push((g, r.result.fuel_l_per_100km));
    }
    plots::curve(
        ctx.figures_dir,
        "fuel_vs_grid.svg",
        "Fuel of the model-V optimum against the grid step",
        "grid step [J]",
        "fuel [l/100 km]",
        vec![Series::samples("model V, NEDC", pts)],
    )?;
    s.figures.push((
        "fuel_vs_grid.svg".into(),
        "Grid convergence of the model-V optimum".into(),
    ));
    Ok(s)
}

pub fn beyond(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: "Beyond the thesis: the gear chosen per step and control for the lowest fuel (no shift cost), against the prescribed gears; both together with the engine switched off when unloaded; and the battery's SOC dependence kept inside the DP.".into(), ..Section::default() };
    let car = ctx.car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    let t = toggles("V")?;
    let run = |t: Toggles, gear| {
        problem::optimize_named(
            &car,
            &nedc,
            &Spec {
                toggles: t,
                grid_j: ctx.grid_j,
                gear,
                best_effort: false,
            },
            "V",
        )
        .map_err(|e| e.to_string())
    };
    let opt = run(t, GearMode::Optimal)?;
    s.rows.push(Row::fuel(
        "beyond/V/optimal_gears",
        opt.result.fuel_l_per_100km,
        None,
    ));
    let both = run(
        Toggles {
            engine_off_unloaded: true,
            ..t
        },
        GearMode::Optimal,
    )?;
    s.rows.push(Row::fuel(
        "beyond/V/optimal_gears_engine_off",
        both.result.fuel_l_per_100km,
        None,
    ));
    // The thesis held the battery at SOC 0.5 inside the DP (§2.4.3); here V_oc and R follow
    // the state's own SOC. The state-dependent solve is slower, so both run on a 500 J grid.
    let g = if ctx.quick { 1000.0 } else { 500.0 };
    let spec = Spec {
        toggles: t,
        grid_j: g,
        gear: GearMode::Cycle,
        best_effort: false,
    };
    let fixed = problem::optimize_named(&car, &nedc, &spec, "V").map_err(|e| e.to_string())?;
    let varying =
        problem::optimize_soc_dependent(&car, &nedc, &spec, 6, "V").map_err(|e| e.to_string())?;
    s.rows.push(Row::fuel(
        format!("beyond/V/battery_at_soc_0.5/{g:.0}J"),
        fixed.result.fuel_l_per_100km,
        None,
    ));
    s.rows.push(Row::fuel(
        format!("beyond/V/battery_soc_dependent/{g:.0}J"),
        varying.result.fuel_l_per_100km,
        None,
    ));
    s.rows.push(Row::other(
        format!("beyond/V/battery_soc_dependent/{g:.0}J/solve_seconds"),
        "solve time",
        crate::row::WALL_CLOCK_S,
        varying.result.solve_seconds,
        None,
    ));
    s.notes.push(format!(
        "SOC-dependent battery: costs at 6 SOCs from 0.3 to 0.8, linear in between, solved by the state-dependent DP ({g} J grid, {:.1} s); the fuel given is the path's at its exact SOCs. The thesis's SOC-independence assumption moves the optimum by {:+.3} %.",
        varying.result.solve_seconds,
        (varying.result.fuel_g / fixed.result.fuel_g - 1.0) * 100.0
    ));
    Ok(s)
}
