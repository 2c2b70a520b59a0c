//! Table 5.5: models I–V, one loss at a time, with their power splits; the car, cycle and
//! models are those of `studies/thesis/5.5.json`.

experiment!(60, "5.5", components_55, "Influence of the components, models I–V (table 5.5)");

use super::shared::{Models};
use super::{cycle, dp, toggles, Ctx};
use crate::plots;
use crate::row::{Row, Section};
use hybrid_ems::trajectory_csv;

/// Table 5.5: models I–V, one loss at a time, with their power splits.
pub fn components_55(ctx: &Ctx<'_>, plan: &Models) -> Result<Section, String> {
    let mut s = Section { what: format!("DP optimum on NEDC, prescribed gears, {} J grid, for the thesis's models adding one loss at a time.", ctx.grid_j), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    for run in &plan.models {
        let m = run.model.as_str();
        let r = dp(&car, &cyc, toggles(m)?, ctx.grid_j, m)?;
        s.rows
            .push(Row::fuel(format!("5.5/{m}"), r.result().fuel_l_per_100km));
        let tag = m.replace('+', "_");
        let file = format!("power_split_{tag}.svg");
        plots::power_split(
            ctx.figures_dir,
            &file,
            &format!("Power split, model {m} (DP, NEDC)"),
            r.points(),
        )?;
        s.figures.push((file, format!("Power split of the DP optimum, model {m}: engine and motor power against the drive power at the gearbox input")));
        s.csv.push((
            format!("dp_{}_model_{tag}.csv", plan.cycle),
            trajectory_csv(r.trace(), r.points(), Some(r.soc())),
        ));
        if run.maps {
            maps(ctx, &car, m, &r, &mut s)?;
        }
        if run.efficiencies {
            s.rows.push(Row::other(
                format!("5.5/{m}/mean_battery_efficiency"),
                "mean battery efficiency",
                "-",
                r.result().mean_battery_efficiency,
            ));
            s.rows.push(Row::other(
                format!("5.5/{m}/mean_motor_efficiency"),
                "mean motor efficiency",
                "-",
                r.result().mean_motor_efficiency,
            ));
        }
    }
    s.notes.push("The thesis does not say what separates \"IV + drag + auxiliaries\" (4.45) from V (4.57); we read it as the clutch's launch losses, on in V only.".into());
    s.notes.push("The motor is a loss model tuned to the thesis's mean efficiency (0.89), not ADVISOR's scaled map; the battery's resistances reproduce the thesis's ±10 kW ↔ −12.351/+8.736 kW.".into());
    s.notes.push(
        "Our mean battery efficiency counts discharge as P_batt/P_s so both directions are ≤ 1."
            .into(),
    );
    Ok(s)
}

/// The torque split, SOC and the engine and motor maps of the optimum of model `m`.
fn maps(
    ctx: &Ctx<'_>,
    car: &hybrid_ems::Powertrain,
    m: &str,
    r: &hybrid_ems::DpRun,
    s: &mut Section,
) -> Result<(), String> {
    let dir = ctx.figures_dir;
    let file = format!("torque_split_{m}.svg");
    plots::torque_split(
        dir,
        &file,
        &format!("Torque split, model {m} (DP, NEDC)"),
        r.points(),
    )?;
    s.figures.push((file, format!("Torque split of the model-{m} optimum: engine and motor torque against the drive torque at the gearbox input")));
    let file = format!("soc_{m}.svg");
    let label = format!("DP model {m}");
    let title = format!("SOC of the model-{m} optimum on NEDC");
    plots::soc(dir, &file, &title, &[(label.as_str(), r.soc())])?;
    s.figures
        .push((file, format!("Battery SOC along the model-{m} optimum")));
    let file = format!("engine_map_{m}.svg");
    let title = format!("Engine operating points, model {m}");
    plots::engine_map(dir, &file, &title, car, r.points())?;
    s.figures.push((
        file,
        format!(
            "Engine operating points of the model-{m} optimum over the BSFC map, with WOT and OOL"
        ),
    ));
    let file = format!("motor_map_{m}.svg");
    let title = format!("Motor operating points, model {m}");
    plots::motor_map(dir, &file, &title, car, r.points())?;
    s.figures.push((
        file,
        format!("Motor operating points of the model-{m} optimum over its efficiency map"),
    ));
    Ok(())
}
