//! Figure 5.7: fuel against a constant η_s of battery + motor; the car, cycle, model and
//! efficiencies are those of `studies/thesis/5.7.json`.

experiment!(70, "5.7", eta_s_57, "Constant efficiency of battery + motor, model VI (figure 5.7)");

use super::{cycle, dp, toggles, Ctx};
use crate::figures::Series;
use crate::plots;
use crate::row::{Row, Section};
use hybrid_ems::Toggles;
use serde::Deserialize;

/// `studies/thesis/5.7.json`: the constant-η_s sweep and the models at their mean η_s.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EtaS {
    /// The preset.
    pub(super) vehicle: String,
    /// The cycle.
    pub(super) cycle: String,
    /// The model whose η_s is held constant (VI).
    pub(super) model: String,
    /// The constant efficiencies, rising.
    pub(super) eta_s: Vec<f64>,
    /// The models whose mean η_s is compared.
    pub(super) means: Vec<String>,
}

/// Figure 5.7: fuel against a constant η_s, and models II–IV at their mean η_s.
pub fn eta_s_57(ctx: &Ctx<'_>, plan: &EtaS) -> Result<Section, String> {
    let mut s = Section { what: format!("Model VI: the basic model with a constant efficiency η_s of battery and motor together, swept from 0 to 1 ({} J grid).", ctx.grid_j), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    let vi = plan.model.as_str();
    let mut pts = Vec::new();
    for &eta in &plan.eta_s {
        let t = Toggles {
            constant_eta_s: Some(eta),
            ..toggles(vi)?
        };
        let r = dp(&car, &cyc, t, ctx.grid_j, vi)?;
        s.rows.push(Row::fuel(
            format!("5.7/{vi}/eta={eta:.3}"),
            r.result().fuel_l_per_100km,
        ));
        pts.push((eta, r.result().fuel_l_per_100km));
    }
    let mut means = Vec::new();
    for m in &plan.means {
        let r = dp(&car, &cyc, toggles(m)?, ctx.grid_j, m)?;
        let eta = r.result().mean_battery_efficiency * r.result().mean_motor_efficiency;
        s.rows.push(Row::other(
            format!("5.7/{m}/mean_eta_s"),
            "mean battery × motor efficiency",
            "-",
            eta,
        ));
        means.push((eta, r.result().fuel_l_per_100km));
    }
    plots::curve(
        ctx.figures_dir,
        "fuel_vs_eta_s.svg",
        "Fuel against the constant efficiency of battery + motor (model VI)",
        "η_s [-]",
        "fuel [l/100 km]",
        vec![
            Series::samples("model VI", pts),
            Series::dots("models II-IV at their mean η_s", means).labelled(plan.means.clone()),
        ],
    )?;
    s.figures.push(("fuel_vs_eta_s.svg".into(), "Fuel of the DP optimum against a constant η_s (line) and models II–IV at their mean efficiencies (dots), as the thesis's figure 5.7".into()));
    Ok(s)
}
