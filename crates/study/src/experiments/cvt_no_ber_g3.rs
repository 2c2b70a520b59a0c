//! Table G.3: the CVT hybrid without brake energy recovery against 60 % BER; the cars, cycle
//! and models are those of `studies/thesis/G.3.json`.

experiment!(110, "G.3", cvt_g3, "CVT hybrid without BER (table G.3)");

use super::shared::{Cvt, MEASURED_NOTE};
use super::{cycle, dp, toggles, toggles_set, Ctx};
use crate::row::{Row, Section};
use hybrid_ems::Toggles;

/// Table G.3: the CVT hybrid without brake energy recovery against 60 % BER.
pub fn cvt_g3(ctx: &Ctx<'_>, plan: &Cvt) -> Result<Section, String> {
    let mut s = Section {
        what: "The CVT hybrid without brake energy recovery against 60 % BER (Appendix G.5)."
            .into(),
        ..Section::default()
    };
    let car = ctx.car(&plan.vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    for c in &plan.cases {
        let with = toggles_set(&c.model, &plan.set)?;
        let without = Toggles { ber: false, ..with };
        let r0 = dp(&car, &cyc, without, ctx.grid_j, &c.model)?;
        let r60 = dp(&car, &cyc, with, ctx.grid_j, &c.model)?;
        s.rows
            .push(Row::grams(format!("G.3/{}/ber0", c.id), r0.result().fuel_g));
        s.rows
            .push(Row::grams(format!("G.3/{}/ber60", c.id), r60.result().fuel_g));
    }
    let measured = ctx.car(&plan.measured)?;
    for c in &plan.cases {
        for ber in [false, true] {
            let t = Toggles {
                ber,
                ..toggles(&c.model)?
            };
            let r = dp(&measured, &cyc, t, ctx.grid_j, &c.model)?;
            let tag = if ber { "ber60" } else { "ber0" };
            s.rows
                .push(Row::grams(format!("G.3m/{}/{tag}", c.id), r.result().fuel_g));
        }
    }
    s.notes.push(MEASURED_NOTE.into());
    Ok(s)
}
