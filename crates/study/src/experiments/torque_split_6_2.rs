//! §6.2: torque-split rules derived from the DP optimum, and their robustness; the car, cycles
//! and model are those of `studies/thesis/6.2.json` (the robustness cycles those of
//! `studies/thesis/robustness.json`).

experiment!(170, "6.2", torque_split_62, "Torque-split rules derived from DP (§6.2) and their robustness");

use super::shared::{Robustness};
use super::{cycle, dp, dp_with, rule_run, rule_run_with, toggles, Ctx};
use crate::plots;
use crate::row::{Row, Section};
use crate::targets;
use hybrid_ems::{Powertrain, Toggles};
use serde::Deserialize;

/// `studies/thesis/6.2.json`: the torque split derived from the DP optimum.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueSplit {
    /// The preset.
    pub(super) vehicle: String,
    /// The model.
    pub(super) model: String,
    /// The cycle the rules are derived on, and the one that tests them (not `--quick`).
    pub(super) cycle: String,
    pub(super) other_cycle: String,
    /// The repeats of the cycle that test charge sustaining.
    pub(super) repeats: usize,
}

/// §6.2: the torque split derived from DP, on its cycle, repeated, on another cycle and on
/// the robustness cycles.
pub fn torque_split_62(ctx: &Ctx<'_>, plan: &TorqueSplit) -> Result<Section, String> {
    let mut s = Section { what: "A torque-split controller (regions on the torque at the gearbox input, §6.2) derived from the model-V DP optimum on NEDC: majority mode per torque bin, least-squares laws inside the regions, then a compass search on the thresholds minimising SOC-corrected fuel on NEDC. Tested on NEDC and, unchanged, on FTP-75 and the robustness cycles.".into(), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let nedc = cycle(&plan.cycle)?;
    let m = plan.model.as_str();
    let t = toggles(m)?;
    let dp_run = dp(&car, &nedc, t, ctx.grid_j, m)?;
    let derived = derive(&car, &nedc, &dp_run, &t)?;
    let rules_c = &derived.0;
    let r = rule_run(&car, &nedc, rules_c, &t, 1)?;
    let above = |rule_g: f64, dp_g: f64| (rule_g / dp_g - 1.0) * 100.0;
    s.rows
        .push(Row::fuel("6.2/torque_split/nedc", r.fuel_l_per_100km));
    s.rows.push(Row::fuel(
        "6.2/torque_split/nedc_corrected",
        r.fuel_corrected_l_per_100km,
    ));
    s.rows
        .push(Row::fuel("6.2/dp/nedc", dp_run.result().fuel_l_per_100km));
    s.rows.push(Row::other(
        "6.2/torque_split/nedc_vs_dp",
        "corrected fuel above DP",
        "%",
        above(r.fuel_corrected_g, dp_run.result().fuel_g),
    ));
    // The targets table's gaps at the same end SOC (no price of energy involved).
    let same_soc = |dp: &hybrid_ems::DpRun, r: &hybrid_ems::RuleRun| -> Result<f64, String> {
        let at = hybrid_ems::dp_fuel_by_end_soc(dp)
            .and_then(|e| Ok(e.at(r.soc_end)?))
            .map_err(|e| e.to_string())?;
        Ok((r.fuel_g / at - 1.0) * 100.0)
    };
    let mut measured = vec![(
        "6.2/torque_split/nedc_vs_dp_same_soc".to_string(),
        same_soc(&dp_run, &r)?,
    )];
    let n = plan.repeats;
    let r5 = rule_run(&car, &nedc, rules_c, &t, n)?;
    let soc = |what: &str, quantity: &str, v: f64| {
        Row::other(
            format!("6.2/torque_split/{n}x_nedc/{what}"),
            quantity,
            "-",
            v,
        )
    };
    s.rows
        .push(soc("soc_min", "lowest SOC", r5.soc_min_reached));
    s.rows
        .push(soc("soc_max", "highest SOC", r5.soc_max_reached));
    if !ctx.quick {
        let ftp = cycle(&plan.other_cycle)?;
        let dp_ftp = dp(&car, &ftp, t, ctx.grid_j, m)?;
        let rf = rule_run(&car, &ftp, rules_c, &t, 1)?;
        s.rows.push(Row::fuel(
            "6.2/torque_split/ftp",
            rf.fuel_corrected_l_per_100km,
        ));
        s.rows
            .push(Row::fuel("6.2/torque_split/ftp_raw", rf.fuel_l_per_100km));
        s.rows.push(Row::other(
            "6.2/torque_split/ftp_vs_dp",
            "corrected fuel above DP",
            "%",
            above(rf.fuel_corrected_g, dp_ftp.result().fuel_g),
        ));
        measured.push((
            "6.2/torque_split/ftp_vs_dp_same_soc".to_string(),
            same_soc(&dp_ftp, &rf)?,
        ));
    }
    measured.extend(s.rows.iter().map(|r| (r.id.clone(), r.ours)));
    s.notes.extend(targets::note("6.2", &measured)?);
    figures_62(ctx, (&dp_run, &r, &r5), n, &mut s)?;
    s.csv.push((
        "rules_torque_split_nedc.csv".into(),
        hybrid_ems::rule_trajectory_csv(&r),
    ));
    s.csv.push((
        "rules_torque_split.json".into(),
        derived.0.to_json().map_err(|e| e.to_string())?.into_bytes(),
    ));
    s.notes.push(format!(
        "The derivation's own report:\n\n```\n{}\n```",
        derived.1.trim_end()
    ));
    if ctx.quick {
        // Quick mode: the robustness row of NEDC is the training run itself.
        s.rows.push(Row::fuel(
            format!("robustness/{}/torque_split", plan.cycle),
            r.fuel_corrected_l_per_100km,
        ));
    } else {
        let cycles = super::plan::<Robustness>("robustness")?.cycles(false);
        robustness_62(ctx, (&car, &t, m), rules_c, cycles, &mut s);
    }
    Ok(s)
}

/// The torque-split controller derived from the DP optimum `dp_run` of `car` on `cyc`.
pub(super) fn derive(
    car: &Powertrain,
    cyc: &hybrid_ems::Trace,
    dp_run: &hybrid_ems::DpRun,
    t: &Toggles,
) -> Result<(hybrid_ems::Controller, String), String> {
    hybrid_ems::derive_rules_on(car, cyc, hybrid_ems::DeriveKind::TorqueSplit, t, dp_run)
        .map_err(|e| e.to_string())
}

/// 6.2's figures: SOC of the DP and of the rules, the rules' torque split, SOC over repeats.
fn figures_62(
    ctx: &Ctx<'_>,
    (dp_run, r, r5): (&hybrid_ems::DpRun, &hybrid_ems::RuleRun, &hybrid_ems::RuleRun),
    n: usize,
    s: &mut Section,
) -> Result<(), String> {
    plots::soc(
        ctx.figures_dir,
        "soc_dp_vs_rules.svg",
        "SOC: DP optimum against the derived torque split (NEDC)",
        &[("DP model V", dp_run.soc()), ("torque split", &r.soc)],
    )?;
    s.figures.push((
        "soc_dp_vs_rules.svg".into(),
        "SOC along the DP optimum and under the torque-split rules derived from it".into(),
    ));
    plots::torque_split(
        ctx.figures_dir,
        "torque_split_rules.svg",
        "Torque split of the derived rules (NEDC)",
        &r.points,
    )?;
    s.figures.push((
        "torque_split_rules.svg".into(),
        "Engine and motor torque under the derived torque-split rules".into(),
    ));
    let file = format!("soc_torque_split_{n}x.svg");
    let label = format!("torque split, {n} x NEDC");
    plots::soc(
        ctx.figures_dir,
        &file,
        &format!("SOC under the torque split over {} NEDCs", words(n)),
        &[(label.as_str(), &r5.soc)],
    )?;
    s.figures.push((
        file,
        format!(
            "The torque split sustains the SOC over {} NEDCs (thesis figure 6.10)",
            words(n)
        ),
    ));
    Ok(())
}

/// A small count in words, as the captions write it.
fn words(n: usize) -> String {
    match n {
        2 => "two".into(),
        3 => "three".into(),
        4 => "four".into(),
        5 => "five".into(),
        _ => n.to_string(),
    }
}

/// The derived rules, unchanged, on each robustness cycle (best effort where the car cannot
/// follow), against the DP there.
fn robustness_62(
    ctx: &Ctx<'_>,
    (car, t, m): (&Powertrain, &Toggles, &str),
    rules_c: &hybrid_ems::Controller,
    cycles: Vec<(String, Result<hybrid_ems::Trace, String>)>,
    s: &mut Section,
) {
    let mut fails = Vec::new();
    for (name, cyc) in cycles {
        let Ok(cyc) = cyc else { continue };
        let dpr = dp_with(car, &cyc, *t, ctx.grid_j, m, true);
        match rule_run_with(car, &cyc, rules_c, t, 1, true) {
            Ok(rr) => {
                if rr.unmet_energy_j > 0.0 {
                    s.notes.push(format!(
                        "{name}: the rules, too, deliver what engine and motor give where the car cannot follow; {:.1} kJ unmet.",
                        rr.unmet_energy_j / 1e3
                    ));
                }
                s.rows.push(Row::fuel(
                    format!("robustness/{name}/torque_split"),
                    rr.fuel_corrected_l_per_100km,
                ));
                if let Ok(d) = dpr {
                    s.rows.push(Row::other(
                        format!("robustness/{name}/torque_split_vs_dp"),
                        "corrected fuel above DP",
                        "%",
                        (rr.fuel_corrected_g / d.result().fuel_g - 1.0) * 100.0,
                    ));
                }
            }
            Err(e) => fails.push(format!("{name}: {e}")),
        }
    }
    for f in fails {
        s.notes.push(format!("Rules not drivable on {f}."));
    }
}
