//! Table G.2: DP of the CVT hybrid, models I–IV; the cars, cycle and models are those of
//! `studies/thesis/G.2.json`.

experiment!(100, "G.2", cvt_g2, "CVT hybrid, DP (table G.2)");

use super::shared::{Cvt, MEASURED_NOTE};
use super::{cycle, dp, toggles, toggles_set, Ctx};
use crate::row::{Row, Section};

/// Table G.2: DP of the CVT hybrid, models I–IV.
pub fn cvt_g2(ctx: &Ctx<'_>, plan: &Cvt) -> Result<Section, String> {
    let mut s = Section { what: format!("DP of the Civic IMA with the CVT on NEDC (engine on its OOL), without CVT losses, auxiliaries or drag as the thesis's Appendix G.3, {} J grid.", ctx.grid_j), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    for c in &plan.cases {
        let t = toggles_set(&c.model, &plan.set)?;
        let r = dp(&car, &cyc, t, ctx.grid_j, &c.model)?;
        s.rows
            .push(Row::grams(format!("G.2/{}", c.id), r.result().fuel_g));
    }
    let measured = ctx.car(&plan.measured)?;
    for c in &plan.cases {
        let r = dp(&measured, &cyc, toggles(&c.model)?, ctx.grid_j, &c.model)?;
        s.rows
            .push(Row::grams(format!("G.2m/{}", c.id), r.result().fuel_g));
    }
    s.notes.push(MEASURED_NOTE.into());
    Ok(s)
}
