//! The grid-convergence series of one model's optimum; the car, cycle, model and grids are
//! those of `studies/thesis/grid.json`.

experiment!(120, "grid", grid_series, "Grid convergence, model V");

use super::{cycle, dp, toggles, Ctx};
use crate::figures::Series;
use crate::plots;
use crate::row::{Row, Section, WALL_CLOCK_S};
use serde::Deserialize;

/// `studies/thesis/grid.json`: one model at grid steps from coarse to fine.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSeries {
    /// The preset.
    vehicle: String,
    /// The cycle.
    cycle: String,
    /// The model.
    model: String,
    /// The grid steps, those of `--quick`, and those `--fine` adds.
    grids_j: Vec<f64>,
    quick_grids_j: Vec<f64>,
    fine_grids_j: Vec<f64>,
}

/// Grid convergence of one model's optimum.
pub fn grid_series(ctx: &Ctx<'_>, plan: &GridSeries) -> Result<Section, String> {
    let mut s = Section { what: "Model V on NEDC at grid steps from 1000 J down (each coarser grid a subset of the finer ones where the steps divide).".into(), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    let mut grids = ctx.pick(&plan.grids_j, &plan.quick_grids_j).to_vec();
    if ctx.fine {
        grids.extend(&plan.fine_grids_j);
    }
    let m = plan.model.as_str();
    let mut pts = Vec::new();
    for g in grids {
        let r = dp(&car, &cyc, toggles(m)?, g, m)?;
        s.rows.push(Row::fuel(
            format!("grid/{g:.0}J"),
            r.result().fuel_l_per_100km,
        ));
        s.rows.push(Row::other(
            format!("grid/{g:.0}J/solve_seconds"),
            "solve time",
            WALL_CLOCK_S,
            r.result().solve_seconds,
        ));
        pts.push((g, r.result().fuel_l_per_100km));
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
