//! The DP optimum on cycles beyond NEDC, the reference of the rules' robustness rows; the car,
//! model and cycles are those of `studies/thesis/robustness.json`.

experiment!(150, "robustness", robustness_dp, "DP optimum on other cycles");

use super::shared::{Robustness};
use super::{dp_with, toggles, Ctx};
use crate::row::{Row, Section};

/// The DP optimum of model V on each cycle, the reference of the rules' robustness rows.
pub fn robustness_dp(ctx: &Ctx<'_>, plan: &Robustness) -> Result<Section, String> {
    let mut s = Section { what: format!("The DP optimum of model V on each cycle ({} J grid), the reference for the rule-based controllers derived on NEDC. UDDS, HWFET, US06 and WLTC class 3b (no prescribed gears) run on the default gear schedule. Where the car cannot follow a trace (no gear and no control deliver a step's demand), the DP and the rules drive that step at the most engine and motor give, and the shortfall is reported.", ctx.grid_j), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let m = plan.model.as_str();
    let t = toggles(m)?;
    let mut failures = Vec::new();
    for (name, cyc) in plan.cycles(ctx.quick) {
        match cyc.and_then(|c| dp_with(&car, &c, t, ctx.grid_j, m, true)) {
            Ok(r) => {
                s.rows.push(Row::fuel(
                    format!("robustness/{name}/dp"),
                    r.result().fuel_l_per_100km,
                ));
                if !r.result().unmet_steps.is_empty() {
                    s.notes.push(format!(
                        "{name}: the car cannot follow the trace at t = {:?} s (engine at full load and the motor at its limit in the gear that gives the most); the DP drives those steps at what they give and leaves {:.1} kJ of the demand unmet.",
                        r.result().unmet_steps,
                        r.result().unmet_energy_j / 1e3
                    ));
                }
            }
            Err(e) => failures.push(format!("{name}: {e}")),
        }
    }
    // A cycle the car cannot follow is a finding, not a failure of the study.
    for f in failures {
        s.notes.push(format!("Not drivable, so no optimum: {f}."));
    }
    Ok(s)
}
