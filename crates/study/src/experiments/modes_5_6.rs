//! Tables 5.2 and 5.6: the hybrid modes, models VII–XI, and model V on FTP-75; the car, cycles
//! and models are those of `studies/thesis/5.6.json`.

experiment!(80, "5.6", modes_56, "Hybrid modes, models VII–XI, and FTP-75 (tables 5.2, 5.6)");

use super::shared::{Models};
use super::{cycle, dp, toggles, Ctx};
use crate::row::{Row, Section};
use hybrid_ems::trajectory_csv;

/// Tables 5.2 and 5.6: models VII–XI, and model V on FTP-75.
pub fn modes_56(ctx: &Ctx<'_>, plan: &Models) -> Result<Section, String> {
    let mut s = Section { what: format!("The full IMA with idle stop, BER and charging switched on step by step (DP, NEDC, {} J grid); model V on FTP-75.", ctx.grid_j), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    for run in &plan.models {
        let m = run.model.as_str();
        let r = dp(&car, &cyc, toggles(m)?, ctx.grid_j, m)?;
        s.rows
            .push(Row::fuel(format!("5.6/{m}"), r.result().fuel_l_per_100km));
        for id in &run.also {
            s.rows.push(Row::fuel(id, r.result().fuel_l_per_100km));
        }
    }
    if let Some(o) = plan.other_cycle.as_ref().filter(|_| !ctx.quick) {
        let m = o.model.as_str();
        let r = dp(&car, &cycle(&o.cycle)?, toggles(m)?, ctx.grid_j, m)?;
        s.rows.push(Row::fuel(&o.id, r.result().fuel_l_per_100km));
        s.csv.push((
            format!("dp_{}_model_{m}.csv", o.cycle),
            trajectory_csv(r.trace(), r.points(), Some(r.soc())),
        ));
    }
    s.notes.push("Our auxiliaries draw on the battery, so idle stop alone (VIII: no BER, no CH) cannot hold the SOC and DP does not use it: VIII equals VII. The thesis counts idle stop as free (its saving equals idle fuel × idle time).".into());
    Ok(s)
}
