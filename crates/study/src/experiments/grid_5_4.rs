//! Table 5.4: model I at three grid steps; the car, cycle, model and grids are those of
//! `studies/thesis/5.4.json`.

experiment!(50, "5.4", grid_54, "Grid step, model I (table 5.4)");

use super::{cycle, dp, toggles, Ctx};
use crate::row::{Row, Section};
use serde::Deserialize;

/// `studies/thesis/5.4.json`: one model at several grid steps.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grids {
    /// The preset.
    pub(super) vehicle: String,
    /// The cycle.
    pub(super) cycle: String,
    /// The model.
    pub(super) model: String,
    /// The grid steps, in report order.
    pub(super) grids_j: Vec<f64>,
}

/// Table 5.4: model I at three grid steps.
pub fn grid_54(ctx: &Ctx<'_>, plan: &Grids) -> Result<Section, String> {
    let mut s = Section { what: "Model I (basic) on NEDC at three grid steps; the 1000 and 500 J grids are subsets of the 100 J grid, so the optimum can only fall as the grid is refined.".into(), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    let m = &plan.model;
    for &g in &plan.grids_j {
        let r = dp(&car, &cyc, toggles(m)?, g, m)?;
        s.rows.push(Row::fuel(
            format!("5.4/{m}/{g:.0}J"),
            r.result().fuel_l_per_100km,
        ));
    }
    Ok(s)
}
