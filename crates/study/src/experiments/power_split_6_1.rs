//! §6.1: the thesis's power-split rules, raw and SOC-corrected, with and without charge
//! sustaining; the car, cycles, model and controllers are those of `studies/thesis/6.1.json`.

experiment!(160, "6.1", power_split_61, "Power-split rule-based controller (§6.1)");

use super::{cycle, named, rule_run, toggles, Ctx};
use crate::plots;
use crate::row::{Row, Section};
use serde::Deserialize;

/// `studies/thesis/6.1.json`: the thesis's power-split rules.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowerSplit {
    /// The preset.
    pub(super) vehicle: String,
    /// The model.
    pub(super) model: String,
    /// The cycle the rules were made for, and the one that tests them (not `--quick`).
    pub(super) cycle: String,
    pub(super) other_cycle: String,
    /// The rules, and the rules with the charge-sustaining wrapper (§6.1.2).
    pub(super) controller: String,
    pub(super) charge_sustaining: String,
    /// The repeats of the cycle the wrapper is driven over.
    pub(super) repeats: Vec<usize>,
}

/// §6.1: the power-split rules, raw and SOC-corrected, with and without charge sustaining.
pub fn power_split_61(ctx: &Ctx<'_>, plan: &PowerSplit) -> Result<Section, String> {
    let mut s = Section { what: "The thesis's power-split rules (§6.1: BER below 0, motor only to 5.2 kW, charge P_em = −0.4 (P_v − 1000 W) to 12 kW, engine only to 25 kW, assist P_em = 0.66 (P_v − 25 kW) above) simulated forward with the battery SOC; raw and SOC-corrected fuel, with and without the charge-sustaining wrapper (§6.1.2).".into(), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let nedc = cycle(&plan.cycle)?;
    let t = toggles(&plan.model)?;
    let ps = named(&plan.controller)?;
    let cs = named(&plan.charge_sustaining)?;
    let raw = rule_run(&car, &nedc, &ps, &t, 1)?;
    s.rows
        .push(Row::fuel("6.1/power_split/nedc_raw", raw.fuel_l_per_100km));
    s.rows.push(Row::fuel(
        "6.1/power_split/nedc_corrected",
        raw.fuel_corrected_l_per_100km,
    ));
    s.rows.push(Row::other(
        "6.1/power_split/nedc_delta_soc",
        "SOC end − start",
        "-",
        raw.delta_soc,
    ));
    let with_cs = rule_run(&car, &nedc, &cs, &t, 1)?;
    s.rows.push(Row::fuel(
        "6.1/power_split/nedc_cs",
        with_cs.fuel_corrected_l_per_100km,
    ));
    let mut traces: Vec<(String, Vec<f64>)> = vec![("power split, NEDC".into(), raw.soc.clone())];
    for &n in &plan.repeats {
        let r = rule_run(&car, &nedc, &cs, &t, n)?;
        s.rows.push(Row::other(
            format!("6.1/power_split_cs/{n}x_nedc/soc_min"),
            "lowest SOC",
            "-",
            r.soc_min_reached,
        ));
        s.rows.push(Row::fuel(
            format!("6.1/power_split_cs/{n}x_nedc"),
            r.fuel_corrected_l_per_100km,
        ));
        if Some(&n) == plan.repeats.first() {
            traces.push((
                format!("power split + charge sustaining, {n} x NEDC"),
                r.soc.clone(),
            ));
        }
    }
    if !ctx.quick {
        let ftp = rule_run(&car, &cycle(&plan.other_cycle)?, &ps, &t, 1)?;
        s.rows.push(Row::fuel(
            "6.1/power_split/ftp",
            ftp.fuel_corrected_l_per_100km,
        ));
        s.rows
            .push(Row::fuel("6.1/power_split/ftp_raw", ftp.fuel_l_per_100km));
    }
    let refs: Vec<(&str, &[f64])> = traces
        .iter()
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect();
    plots::soc(
        ctx.figures_dir,
        "soc_power_split.svg",
        "SOC under the power-split rules",
        &refs,
    )?;
    s.figures.push(("soc_power_split.svg".into(), "SOC under the thesis's power split on NEDC, and with charge sustaining over three NEDCs (thesis figure 6.5)".into()));
    plots::power_split(
        ctx.figures_dir,
        "power_split_rules.svg",
        "Power split of the power-split rules (NEDC)",
        &raw.points,
    )?;
    s.figures.push((
        "power_split_rules.svg".into(),
        "Engine and motor power under the power-split rules on NEDC".into(),
    ));
    s.csv.push((
        "rules_power_split_nedc.csv".into(),
        hybrid_ems::rule_trajectory_csv(&raw),
    ));
    s.notes.push(format!("SOC correction: the energy difference is charged at the most efficient charging point found from the maps (thesis figure 6.4): {:.1} kW of engine power at {:.0} rpm, {:.3e} g per joule stored. The thesis used 10 kW at 0.737 g/s and counted all 10 kW as stored.", raw.charge_point.engine_w / 1e3, raw.charge_point.speed_rad_s * 30.0 / std::f64::consts::PI, raw.charge_point.fuel_g_per_j));
    s.notes.push(format!("Without the wrapper the rules run into the SOC window (lowest SOC {:.3}); the simulator then cuts the battery power back ({} fallback steps), so raw fuel is below the DP's only because the battery ends {:.3} lower.", raw.soc_min_reached, raw.fallback_steps, -raw.delta_soc));
    Ok(s)
}
