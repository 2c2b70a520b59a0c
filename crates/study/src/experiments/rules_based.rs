//! Rule-based controllers (§6.1, §6.2) and the robustness table.

use super::Ctx;
use super::{cycle, dp, dp_with, toggles};
use crate::plots;
use crate::row::{Row, Section};
use drivetrain::{Powertrain, Toggles};

/// The cycles of the robustness table, all built in (US06 and WLTC 3b ship in `crates/cycles/data`).
pub fn robustness_cycles(quick: bool) -> Vec<(String, Result<cycles::Cycle, String>)> {
    let names: &[&str] = if quick {
        &["nedc"]
    } else {
        &["ftp75", "udds", "hwfet", "us06", "wltc_3b"]
    };
    names.iter().map(|n| ((*n).to_owned(), cycle(n))).collect()
}

pub fn robustness_dp(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: format!("The DP optimum of model V on each cycle ({} J grid), the reference for the rule-based controllers derived on NEDC. UDDS, HWFET, US06 and WLTC class 3b (no prescribed gears) run on the default gear schedule. Where the car cannot follow a trace (no gear and no control deliver a step's demand), the DP and the rules drive that step at the most engine and motor give, and the shortfall is reported.", ctx.grid_j), ..Section::default() };
    let car = ctx.car("civic_ima_mt")?;
    let mut failures = Vec::new();
    for (name, cyc) in robustness_cycles(ctx.quick) {
        let t = toggles("V").unwrap_or_default();
        match cyc.and_then(|c| dp_with(&car, &c, t, ctx.grid_j, "V", true)) {
            Ok(r) => {
                s.rows.push(Row::fuel(
                    format!("robustness/{name}/dp"),
                    r.result.fuel_l_per_100km,
                    None,
                ));
                if !r.result.unmet_steps.is_empty() {
                    s.notes.push(format!(
                        "{name}: the car cannot follow the trace at t = {:?} s (engine at full load and the motor at its limit in the gear that gives the most); the DP drives those steps at what they give and leaves {:.1} kJ of the demand unmet.",
                        r.result.unmet_steps,
                        r.result.unmet_energy_j / 1e3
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

/// A forward run of a fresh copy of `controller` (its state starts anew each run).
pub(super) fn rule_run(
    car: &Powertrain,
    cyc: &cycles::Cycle,
    controller: &dyn rules::Controller,
    t: &Toggles,
    repeat: usize,
) -> Result<rules::RuleRun, String> {
    rule_run_with(car, cyc, controller, t, repeat, false)
}

/// [`rule_run`], optionally best effort where the car cannot follow the trace.
fn rule_run_with(
    car: &Powertrain,
    cyc: &cycles::Cycle,
    controller: &dyn rules::Controller,
    t: &Toggles,
    repeat: usize,
    best_effort: bool,
) -> Result<rules::RuleRun, String> {
    let opts = rules::SimOptions {
        repeat,
        soc0: None,
        best_effort,
    };
    let mut c = controller.clone_box();
    rules::simulate(car, cyc, c.as_mut(), t, &opts).map_err(|e| e.to_string())
}

/// A built-in controller by name.
pub(super) fn named(name: &str) -> Result<Box<dyn rules::Controller>, String> {
    rules::controller_by_name_or_path(name).map_err(|e| e.to_string())
}

pub fn power_split_61(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: "The thesis's power-split rules (§6.1: BER below 0, motor only to 5.2 kW, charge P_em = −0.4 (P_v − 1000 W) to 12 kW, engine only to 25 kW, assist P_em = 0.66 (P_v − 25 kW) above) simulated forward with the battery SOC; raw and SOC-corrected fuel, with and without the charge-sustaining wrapper (§6.1.2).".into(), ..Section::default() };
    let car = ctx.car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    let t = toggles("V")?;
    let ps = named("power-split")?;
    let cs = named("power-split-cs")?;
    let raw = rule_run(&car, &nedc, ps.as_ref(), &t, 1)?;
    s.rows.push(Row::fuel(
        "6.1/power_split/nedc_raw",
        raw.fuel_l_per_100km,
        Some(4.42),
    ));
    s.rows.push(Row::fuel(
        "6.1/power_split/nedc_corrected",
        raw.fuel_corrected_l_per_100km,
        Some(4.62),
    ));
    s.rows.push(Row::other(
        "6.1/power_split/nedc_delta_soc",
        "SOC end − start",
        "-",
        raw.delta_soc,
        None,
    ));
    let with_cs = rule_run(&car, &nedc, cs.as_ref(), &t, 1)?;
    s.rows.push(Row::fuel(
        "6.1/power_split/nedc_cs",
        with_cs.fuel_corrected_l_per_100km,
        Some(4.67),
    ));
    let mut traces: Vec<(String, Vec<f64>)> = vec![("power split, NEDC".into(), raw.soc.clone())];
    for n in [3usize, 5] {
        let r = rule_run(&car, &nedc, cs.as_ref(), &t, n)?;
        s.rows.push(Row::other(
            format!("6.1/power_split_cs/{n}x_nedc/soc_min"),
            "lowest SOC",
            "-",
            r.soc_min_reached,
            Some(0.3),
        ));
        s.rows.push(Row::fuel(
            format!("6.1/power_split_cs/{n}x_nedc"),
            r.fuel_corrected_l_per_100km,
            None,
        ));
        if n == 3 {
            traces.push((
                "power split + charge sustaining, 3 x NEDC".into(),
                r.soc.clone(),
            ));
        }
    }
    if !ctx.quick {
        let ftp = rule_run(&car, &cycle("ftp75")?, ps.as_ref(), &t, 1)?;
        s.rows.push(Row::fuel(
            "6.1/power_split/ftp",
            ftp.fuel_corrected_l_per_100km,
            Some(5.09),
        ));
        s.rows.push(Row::fuel(
            "6.1/power_split/ftp_raw",
            ftp.fuel_l_per_100km,
            None,
        ));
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
        rules::trajectory_csv(&raw).into_bytes(),
    ));
    s.notes.push(format!("SOC correction: the energy difference is charged at the most efficient charging point found from the maps (thesis figure 6.4): {:.1} kW of engine power at {:.0} rpm, {:.3e} g per joule stored. The thesis used 10 kW at 0.737 g/s and counted all 10 kW as stored.", raw.charge_point.engine_w / 1e3, raw.charge_point.speed_rad_s * 30.0 / std::f64::consts::PI, raw.charge_point.fuel_g_per_j));
    s.notes.push(format!("Without the wrapper the rules run into the SOC window (lowest SOC {:.3}); the simulator then cuts the battery power back ({} fallback steps), so raw fuel is below the DP's only because the battery ends {:.3} lower.", raw.soc_min_reached, raw.fallback_steps, -raw.delta_soc));
    Ok(s)
}

pub fn torque_split_62(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: "A torque-split controller (regions on the torque at the gearbox input, §6.2) derived from the model-V DP optimum on NEDC: majority mode per torque bin, least-squares laws inside the regions, then a compass search on the thresholds minimising SOC-corrected fuel on NEDC. Tested on NEDC and, unchanged, on FTP-75 and the robustness cycles.".into(), ..Section::default() };
    let car = ctx.car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    let t = toggles("V")?;
    let dp_run = dp(&car, &nedc, t, ctx.grid_j, "V")?;
    let derived = rules::derive(
        &car,
        &nedc,
        &dp_run,
        rules::RuleKind::TorqueSplit,
        &t,
        &rules::DeriveOptions::default(),
    )
    .map_err(|e| e.to_string())?;
    let rules_c = derived.controller.as_ref();
    let r = rule_run(&car, &nedc, rules_c, &t, 1)?;
    s.rows.push(Row::fuel(
        "6.2/torque_split/nedc",
        r.fuel_l_per_100km,
        Some(4.62),
    ));
    s.rows.push(Row::fuel(
        "6.2/torque_split/nedc_corrected",
        r.fuel_corrected_l_per_100km,
        Some(4.61),
    ));
    s.rows.push(Row::fuel(
        "6.2/dp/nedc",
        dp_run.result.fuel_l_per_100km,
        Some(4.57),
    ));
    s.rows.push(Row::other(
        "6.2/torque_split/nedc_vs_dp",
        "corrected fuel above DP",
        "%",
        (r.fuel_corrected_g / dp_run.result.fuel_g - 1.0) * 100.0,
        Some((4.61 / 4.57 - 1.0) * 100.0),
    ));
    let r5 = rule_run(&car, &nedc, rules_c, &t, 5)?;
    s.rows.push(Row::other(
        "6.2/torque_split/5x_nedc/soc_min",
        "lowest SOC",
        "-",
        r5.soc_min_reached,
        None,
    ));
    s.rows.push(Row::other(
        "6.2/torque_split/5x_nedc/soc_max",
        "highest SOC",
        "-",
        r5.soc_max_reached,
        None,
    ));
    if !ctx.quick {
        let ftp = cycle("ftp75")?;
        let dp_ftp = dp(&car, &ftp, t, ctx.grid_j, "V")?;
        let rf = rule_run(&car, &ftp, rules_c, &t, 1)?;
        s.rows.push(Row::fuel(
            "6.2/torque_split/ftp",
            rf.fuel_corrected_l_per_100km,
            Some(4.8),
        ));
        s.rows.push(Row::fuel(
            "6.2/torque_split/ftp_raw",
            rf.fuel_l_per_100km,
            None,
        ));
        s.rows.push(Row::other(
            "6.2/torque_split/ftp_vs_dp",
            "corrected fuel above DP",
            "%",
            (rf.fuel_corrected_g / dp_ftp.result.fuel_g - 1.0) * 100.0,
            Some(0.0),
        ));
    }
    plots::soc(
        ctx.figures_dir,
        "soc_dp_vs_rules.svg",
        "SOC: DP optimum against the derived torque split (NEDC)",
        &[("DP model V", &dp_run.soc), ("torque split", &r.soc)],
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
    plots::soc(
        ctx.figures_dir,
        "soc_torque_split_5x.svg",
        "SOC under the torque split over five NEDCs",
        &[("torque split, 5 x NEDC", &r5.soc)],
    )?;
    s.figures.push((
        "soc_torque_split_5x.svg".into(),
        "The torque split sustains the SOC over five NEDCs (thesis figure 6.10)".into(),
    ));
    s.csv.push((
        "rules_torque_split_nedc.csv".into(),
        rules::trajectory_csv(&r).into_bytes(),
    ));
    s.csv.push((
        "rules_torque_split.json".into(),
        serde_json::to_string_pretty(&derived.controller)
            .map_err(|e| e.to_string())?
            .into_bytes(),
    ));
    s.notes.push(format!(
        "The derivation's own report:\n\n```\n{}\n```",
        derived.report.trim_end()
    ));
    if !ctx.quick {
        let mut fails = Vec::new();
        for (name, cyc) in robustness_cycles(false) {
            let Ok(cyc) = cyc else { continue };
            let dpr = dp_with(&car, &cyc, t, ctx.grid_j, "V", true);
            match rule_run_with(&car, &cyc, rules_c, &t, 1, true) {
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
                        None,
                    ));
                    if let Ok(d) = dpr {
                        s.rows.push(Row::other(
                            format!("robustness/{name}/torque_split_vs_dp"),
                            "corrected fuel above DP",
                            "%",
                            (rr.fuel_corrected_g / d.result.fuel_g - 1.0) * 100.0,
                            None,
                        ));
                    }
                }
                Err(e) => fails.push(format!("{name}: {e}")),
            }
        }
        for f in fails {
            s.notes.push(format!("Rules not drivable on {f}."));
        }
    } else {
        // Quick mode: the robustness row of NEDC is the training run itself.
        s.rows.push(Row::fuel(
            "robustness/nedc/torque_split",
            r.fuel_corrected_l_per_100km,
            None,
        ));
    }
    Ok(s)
}
