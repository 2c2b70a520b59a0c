//! DP of the hybrid: grid, models I–XI, η_s, engine off, CVT (tables 5.4–5.6, fig. 5.7, 6.3,
//! G.2, G.3); the car, cycle, models and grids of each are in `studies/thesis/<id>.json`.

use super::{cycle, dp, toggles, toggles_set, Ctx};
use crate::figures::Series;
use crate::plots;
use crate::row::{Row, Section};
use api::trajectory::trajectory_csv;
use drivetrain::Toggles;
use serde::Deserialize;
use serde_json::{Map, Value};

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
            r.result.fuel_l_per_100km,
        ));
    }
    Ok(s)
}

/// `studies/thesis/{5.5,5.6}.json`: a car on a cycle under several models.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Models {
    /// The preset.
    pub(super) vehicle: String,
    /// The cycle.
    pub(super) cycle: String,
    /// The models, in report order.
    pub(super) models: Vec<ModelRun>,
    /// A further run on another cycle (5.6: model V on FTP-75), not under `--quick`.
    #[serde(default)]
    pub(super) other_cycle: Option<OtherCycle>,
}

/// One model of [`Models`] and what else it reports.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelRun {
    /// The thesis model.
    pub(super) model: String,
    /// Its mean battery and motor efficiencies as rows too.
    #[serde(default)]
    pub(super) efficiencies: bool,
    /// Its torque split, SOC and the engine's and motor's operating points as figures.
    #[serde(default)]
    pub(super) maps: bool,
    /// Further ids its fuel is reported under (the same run in another table).
    #[serde(default)]
    pub(super) also: Vec<String>,
}

/// The run of [`Models::other_cycle`].
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OtherCycle {
    /// Its row.
    pub(super) id: String,
    /// The cycle.
    pub(super) cycle: String,
    /// The model.
    pub(super) model: String,
}

/// Table 5.5: models I–V, one loss at a time, with their power splits.
pub fn components_55(ctx: &Ctx<'_>, plan: &Models) -> Result<Section, String> {
    let mut s = Section { what: format!("DP optimum on NEDC, prescribed gears, {} J grid, for the thesis's models adding one loss at a time.", ctx.grid_j), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    for run in &plan.models {
        let m = run.model.as_str();
        let r = dp(&car, &cyc, toggles(m)?, ctx.grid_j, m)?;
        s.rows
            .push(Row::fuel(format!("5.5/{m}"), r.result.fuel_l_per_100km));
        let tag = m.replace('+', "_");
        let file = format!("power_split_{tag}.svg");
        plots::power_split(
            ctx.figures_dir,
            &file,
            &format!("Power split, model {m} (DP, NEDC)"),
            &r.points,
        )?;
        s.figures.push((file, format!("Power split of the DP optimum, model {m}: engine and motor power against the drive power at the gearbox input")));
        s.csv.push((
            format!("dp_{}_model_{tag}.csv", plan.cycle),
            trajectory_csv(&r.problem.cycle, &r.points, &r.soc),
        ));
        if run.maps {
            maps(ctx, &car, m, &r, &mut s)?;
        }
        if run.efficiencies {
            s.rows.push(Row::other(
                format!("5.5/{m}/mean_battery_efficiency"),
                "mean battery efficiency",
                "-",
                r.result.mean_battery_efficiency,
            ));
            s.rows.push(Row::other(
                format!("5.5/{m}/mean_motor_efficiency"),
                "mean motor efficiency",
                "-",
                r.result.mean_motor_efficiency,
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
    car: &drivetrain::Powertrain,
    m: &str,
    r: &problem::Run,
    s: &mut Section,
) -> Result<(), String> {
    let dir = ctx.figures_dir;
    let file = format!("torque_split_{m}.svg");
    plots::torque_split(
        dir,
        &file,
        &format!("Torque split, model {m} (DP, NEDC)"),
        &r.points,
    )?;
    s.figures.push((file, format!("Torque split of the model-{m} optimum: engine and motor torque against the drive torque at the gearbox input")));
    let file = format!("soc_{m}.svg");
    let label = format!("DP model {m}");
    let title = format!("SOC of the model-{m} optimum on NEDC");
    plots::soc(dir, &file, &title, &[(label.as_str(), &r.soc)])?;
    s.figures
        .push((file, format!("Battery SOC along the model-{m} optimum")));
    let file = format!("engine_map_{m}.svg");
    let title = format!("Engine operating points, model {m}");
    plots::engine_map(dir, &file, &title, car, &r.points)?;
    s.figures.push((
        file,
        format!(
            "Engine operating points of the model-{m} optimum over the BSFC map, with WOT and OOL"
        ),
    ));
    let file = format!("motor_map_{m}.svg");
    let title = format!("Motor operating points, model {m}");
    plots::motor_map(dir, &file, &title, car, &r.points)?;
    s.figures.push((
        file,
        format!("Motor operating points of the model-{m} optimum over its efficiency map"),
    ));
    Ok(())
}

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
            r.result.fuel_l_per_100km,
        ));
        pts.push((eta, r.result.fuel_l_per_100km));
    }
    let mut means = Vec::new();
    for m in &plan.means {
        let r = dp(&car, &cyc, toggles(m)?, ctx.grid_j, m)?;
        let eta = r.result.mean_battery_efficiency * r.result.mean_motor_efficiency;
        s.rows.push(Row::other(
            format!("5.7/{m}/mean_eta_s"),
            "mean battery × motor efficiency",
            "-",
            eta,
        ));
        means.push((eta, r.result.fuel_l_per_100km));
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

/// Tables 5.2 and 5.6: models VII–XI, and model V on FTP-75.
pub fn modes_56(ctx: &Ctx<'_>, plan: &Models) -> Result<Section, String> {
    let mut s = Section { what: format!("The full IMA with idle stop, BER and charging switched on step by step (DP, NEDC, {} J grid); model V on FTP-75.", ctx.grid_j), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    for run in &plan.models {
        let m = run.model.as_str();
        let r = dp(&car, &cyc, toggles(m)?, ctx.grid_j, m)?;
        s.rows
            .push(Row::fuel(format!("5.6/{m}"), r.result.fuel_l_per_100km));
        for id in &run.also {
            s.rows.push(Row::fuel(id, r.result.fuel_l_per_100km));
        }
    }
    if let Some(o) = plan.other_cycle.as_ref().filter(|_| !ctx.quick) {
        let m = o.model.as_str();
        let r = dp(&car, &cycle(&o.cycle)?, toggles(m)?, ctx.grid_j, m)?;
        s.rows.push(Row::fuel(&o.id, r.result.fuel_l_per_100km));
        s.csv.push((
            format!("dp_{}_model_{m}.csv", o.cycle),
            trajectory_csv(&r.problem.cycle, &r.points, &r.soc),
        ));
    }
    s.notes.push("Our auxiliaries draw on the battery, so idle stop alone (VIII: no BER, no CH) cannot hold the SOC and DP does not use it: VIII equals VII. The thesis counts idle stop as free (its saving equals idle fuel × idle time).".into());
    Ok(s)
}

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
        r.result.fuel_l_per_100km,
    ));
    s.notes.push("The thesis estimated 4.1 by subtracting idle fuel over the DP's 173 s of BER and 312 s of motor-only; here DP re-optimises with the engine off, so it may also choose those modes more often.".into());
    Ok(s)
}

/// `studies/thesis/{G.2,G.3}.json`: the CVT hybrid as the thesis ran it, and with a measured
/// CVT map.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cvt {
    /// The preset as the thesis ran it.
    pub(super) vehicle: String,
    /// The preset with the measured CVT map (`G.2m/`, `G.3m/`), run with its losses.
    pub(super) measured: String,
    /// The cycle.
    pub(super) cycle: String,
    /// The switches the thesis's CVT runs change from each model (Appendix G.3: no CVT
    /// losses; models I–IV have no auxiliaries and no drag anyway).
    pub(super) set: Map<String, Value>,
    /// The cases: id and model.
    pub(super) cases: Vec<Case>,
}

/// One case of [`Cvt`].
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Its id under `G.2/`, `G.3/`.
    pub(super) id: String,
    /// The thesis model.
    pub(super) model: String,
}

/// Table G.2: DP of the CVT hybrid, models I–IV.
pub fn cvt_g2(ctx: &Ctx<'_>, plan: &Cvt) -> Result<Section, String> {
    let mut s = Section { what: format!("DP of the Civic IMA with the CVT on NEDC (engine on its OOL), without CVT losses, auxiliaries or drag as the thesis's Appendix G.3, {} J grid.", ctx.grid_j), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    for c in &plan.cases {
        let t = toggles_set(&c.model, &plan.set)?;
        let r = dp(&car, &cyc, t, ctx.grid_j, &c.model)?;
        s.rows
            .push(Row::grams(format!("G.2/{}", c.id), r.result.fuel_g));
    }
    let measured = ctx.car(&plan.measured)?;
    for c in &plan.cases {
        let r = dp(&measured, &cyc, toggles(&c.model)?, ctx.grid_j, &c.model)?;
        s.rows
            .push(Row::grams(format!("G.2m/{}", c.id), r.result.fuel_g));
    }
    s.notes.push(MEASURED_NOTE.into());
    Ok(s)
}

const MEASURED_NOTE: &str = "`G.2m/…`, `G.3m/…`: the same DP with the CVT's losses in, from the measured efficiency map of the Subaru Justy ECVT (ADVISOR's TX_CVT50_SUBARU, `vehicles/civic_ima_cvt_measured.json`); the thesis's G.2 and G.3 leave CVT losses out, so these show what a real CVT would add, not a reproduction.";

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
            .push(Row::grams(format!("G.3/{}/ber0", c.id), r0.result.fuel_g));
        s.rows
            .push(Row::grams(format!("G.3/{}/ber60", c.id), r60.result.fuel_g));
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
                .push(Row::grams(format!("G.3m/{}/{tag}", c.id), r.result.fuel_g));
        }
    }
    s.notes.push(MEASURED_NOTE.into());
    Ok(s)
}
