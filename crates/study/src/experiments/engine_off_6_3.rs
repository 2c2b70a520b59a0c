//! §6.3: model V with the engine off in motor-only and braking modes; the car, cycle, model
//! and switches are those of `studies/thesis/6.3.json`.

experiment!(90, "6.3", engine_off_63, "Engine off in motor-only and braking modes (§6.3)");

use super::{cycle, dp, toggles_set, Ctx};
use crate::row::{Row, Section};
use serde::Deserialize;
use serde_json::{Map, Value};

/// `studies/thesis/6.3.json`: one model with some switches changed.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variant {
    /// The preset.
    pub(super) vehicle: String,
    /// The cycle.
    pub(super) cycle: String,
    /// The thesis model.
    pub(super) model: String,
    /// The switches changed from it.
    pub(super) set: Map<String, Value>,
}

/// §6.3: model V with the engine off in motor-only and braking modes.
pub fn engine_off_63(ctx: &Ctx<'_>, plan: &Variant) -> Result<Section, String> {
    let mut s = Section { what: "Model V with the engine switched off, not idling, in motor-only and braking modes (the thesis's recommendation, §6.3), solved by DP.".into(), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let t = toggles_set(&plan.model, &plan.set)?;
    let label = format!("{}, engine off", plan.model);
    let r = dp(&car, &cycle(&plan.cycle)?, t, ctx.grid_j, &label)?;
    s.rows.push(Row::fuel(
        format!("6.3/engine_off/{}", plan.cycle),
        r.result().fuel_l_per_100km,
    ));
    s.notes.push("The thesis estimated 4.1 by subtracting idle fuel over the DP's 173 s of BER and 312 s of motor-only; here DP re-optimises with the engine off, so it may also choose those modes more often.".into());
    Ok(s)
}
