//! Beyond the thesis (issue 26): how far FASTSim 3.1.0's own rule-based HEV control lies above
//! the optimum. FASTSim's fuel and SOC come from `studies/fastsim/fastsim_hev.json` (FASTSim's
//! results, written by `studies/fastsim/regenerate.py`); the car is FASTSim's file imported
//! here (`data/fastsim/`), its DP optimum solved to end at FASTSim's SOC balance, and ECMS and
//! A-ECMS priced by the DP costate on one cycle; the plan is `studies/thesis/fastsim.json`.

experiment!(217, "fastsim", fastsim, "FASTSim's HEV control against the DP optimum (issue 26)");

use super::{cycle, dp, toggles, Ctx};
use crate::bars;
use crate::row::{Row, Section};
use hybrid_ems::{Controller, Powertrain};
use rayon::prelude::*;
use serde::Deserialize;

/// `studies/thesis/fastsim.json`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fastsim {
    /// FASTSim's HEVs, by the name of their file in `data/fastsim/`.
    pub(super) vehicles: Vec<Car>,
    /// The model our runs are driven under.
    pub(super) model: String,
    /// The cycles, and those of `--quick`.
    pub(super) cycles: Vec<String>,
    pub(super) quick_cycles: Vec<String>,
    /// The cycle whose DP costate prices ECMS and A-ECMS on every cycle.
    pub(super) costate_cycle: String,
    /// The DP's grid (J) but under `--fine` (the study's grid then) and `--quick` (its
    /// 1000 J): coarser than the study's 100 J to keep the default study within its time.
    pub(super) grid_j: f64,
}

/// One of FASTSim's HEVs.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Car {
    /// Its file in `data/fastsim/` and in the fixture.
    pub(super) file: String,
    /// Its name in the figure.
    pub(super) short: String,
}

/// FASTSim's files the study carries (embedded, so the study runs from any directory).
const FILES: [(&str, &str); 1] = [(
    "2016_TOYOTA_Prius_Two.yaml",
    include_str!("../../../../data/fastsim/2016_TOYOTA_Prius_Two.yaml"),
)];
/// FASTSim's own results on them.
const RESULTS: &str = include_str!("../../../../studies/fastsim/fastsim_hev.json");

/// One run of FASTSim's in the fixture.
#[derive(Debug, Deserialize)]
struct FastsimRun {
    vehicle: String,
    cycle: String,
    fuel_energy_j: f64,
    soc_start: f64,
    soc_end: f64,
}

#[derive(Debug, Deserialize)]
struct Results {
    runs: Vec<FastsimRun>,
}

/// One cycle's fuel by method (g) and each above the DP at the method's own end SOC (%).
struct Outcome {
    cycle: String,
    fastsim: (f64, f64),
    dp_g: f64,
    online: Vec<(&'static str, &'static str, f64, f64)>,
}

/// FASTSim's control, ECMS and A-ECMS against the DP, per car and cycle.
pub fn fastsim(ctx: &Ctx<'_>, plan: &Fastsim) -> Result<Section, String> {
    let mut s = Section {
        what: format!("FASTSim 3.1.0's HEVs, imported (`crates/fastsim`), on model {} and the {} J grid (a coarser grid than the study's 100 J overstates the optimum, so each `above_dp` is if anything too small; `--fine` solves on the study's grid): FASTSim's own rule-based control (its fuel energy from studies/fastsim/fastsim_hev.json, turned into grams at the imported engine's heating value) against our DP optimum solved to end at FASTSim's SOC balance (FASTSim runs charge balanced: it repeats a cycle until its start and end SOC agree), and ECMS and A-ECMS with s (s₀) the DP costate on {}; each method's `above_dp` is its fuel above the DP optimum ending where the method ended.", plan.model, grid_j(ctx, plan), plan.costate_cycle),
        ..Section::default()
    };
    let results: Results = serde_json::from_str(RESULTS)
        .map_err(|e| format!("studies/fastsim/fastsim_hev.json: {e}"))?;
    let (mut groups, mut series) = (Vec::new(), Vec::<(String, Vec<Option<f64>>)>::new());
    for car in &plan.vehicles {
        let outcomes = one_car(ctx, plan, car, &results)?;
        let mut table = String::from("| cycle | method | fuel g | above DP % |\n|---|---|---|---|\n");
        for o in outcomes {
            let id = format!("fastsim/{}/{}", car.file.trim_end_matches(".yaml"), o.cycle);
            s.rows.push(Row::grams(format!("{id}/dp/fuel"), o.dp_g));
            table.push_str(&format!("| {} | DP optimum | {:.1} | 0 |\n", o.cycle, o.dp_g));
            groups.push(format!("{} {}", car.short, o.cycle));
            let all = std::iter::once(("fastsim", "FASTSim's control", o.fastsim.0, o.fastsim.1))
                .chain(o.online.iter().copied());
            for (k, (method, label, g, above)) in all.enumerate() {
                s.rows.push(Row::grams(format!("{id}/{method}/fuel"), g));
                s.rows.push(Row::other(format!("{id}/{method}/above_dp"), "fuel above DP", "%", above));
                table.push_str(&format!("| {} | {label} | {g:.1} | {above:.2} |\n", o.cycle));
                if series.len() <= k {
                    series.push((label.to_string(), Vec::new()));
                }
                series[k].1.resize(groups.len() - 1, None);
                series[k].1.push(Some(above));
            }
        }
        s.notes.push(format!("{}: FASTSim's control above the optimum\n\n{table}", car.file));
    }
    let file = "fastsim_vs_dp.svg";
    bars::grouped(&ctx.figures_dir.join(file), "FASTSim's HEV control against the optimum", "% above DP (same end SOC)", &groups, &series)?;
    s.figures.push((file.into(), "Fuel of FASTSim's own control, ECMS and A-ECMS above the DP optimum ending at the SOC each ended at".into()));
    s.notes.push("ECMS chooses machine powers continuously, the DP on its grid, so ECMS may come out below the DP (more so on a coarse grid); FASTSim's control and the DP are compared at FASTSim's SOC balance, the online controllers at the SOC each ended at.".into());
    s.notes.push("The imported car is FASTSim's (crates/fastsim, its notes name every assumption: speeds, voltage, the parallel layout); FASTSim's control runs on FASTSim's power flow, ours on the import, which agree for the conventional Fusion within 0.001 % (crates/python/tests/test_fastsim.py), not checked step by step for the HEV.".into());
    Ok(s)
}

/// The DP grid of this experiment: the plan's, the study's under `--fine` or when coarser.
fn grid_j(ctx: &Ctx<'_>, plan: &Fastsim) -> f64 {
    if ctx.fine {
        ctx.grid_j
    } else {
        plan.grid_j.max(ctx.grid_j)
    }
}

/// Every cycle of one car: FASTSim's run from the fixture, the DP, ECMS and A-ECMS.
fn one_car(
    ctx: &Ctx<'_>,
    plan: &Fastsim,
    car: &Car,
    results: &Results,
) -> Result<Vec<Outcome>, String> {
    let yaml = FILES
        .iter()
        .find(|(name, _)| *name == car.file)
        .ok_or_else(|| {
            format!(
                "studies/thesis/fastsim.json: no FASTSim file {} in the study",
                car.file
            )
        })?
        .1;
    let v = hybrid_ems::Vehicle::from_fastsim_yaml(yaml, &car.file).map_err(|e| e.to_string())?;
    let pt = v.into_powertrain().map_err(|e| e.to_string())?;
    let t = toggles(&plan.model)?;
    let grid = grid_j(ctx, plan);
    let mut names: Vec<&String> = ctx.pick(&plan.cycles, &plan.quick_cycles).iter().collect();
    let shown = names.len();
    if !names.contains(&&plan.costate_cycle) {
        names.push(&plan.costate_cycle);
    }
    let dps = names
        .par_iter()
        .map(|name| dp(&pt, &cycle(name)?, t, grid, &plan.model))
        .collect::<Result<Vec<_>, String>>()?;
    let k = names
        .iter()
        .position(|n| **n == plan.costate_cycle)
        .unwrap_or(0);
    let s_costate = hybrid_ems::equivalence_from_dp(&dps[k]).map_err(|e| e.to_string())?;
    names[..shown]
        .par_iter()
        .zip(&dps[..shown])
        .map(|(name, run)| {
            let theirs = results
                .runs
                .iter()
                .find(|r| r.vehicle == car.file && r.cycle == **name)
                .ok_or_else(|| {
                    format!(
                        "studies/fastsim/fastsim_hev.json: no run of {} on {name}",
                        car.file
                    )
                })?;
            one_cycle(plan, &pt, (name, run), theirs, s_costate)
        })
        .collect()
}

/// One cycle: the DP and its fuel by end SOC, FASTSim's fuel at its SOC balance, the ECMS runs.
fn one_cycle(
    plan: &Fastsim,
    pt: &Powertrain,
    (name, run): (&str, &hybrid_ems::DpRun),
    theirs: &FastsimRun,
    s: f64,
) -> Result<Outcome, String> {
    let t = toggles(&plan.model)?;
    let cyc = cycle(name)?;
    let end = hybrid_ems::dp_fuel_by_end_soc(run).map_err(|e| e.to_string())?;
    let soc0 = run.result().soc_start;
    let above = |g: f64, soc_end: f64| -> Result<f64, String> {
        Ok((g / end.at(soc_end).map_err(|e| e.to_string())? - 1.0) * 100.0)
    };
    let lhv = pt.engine().lhv_j_g;
    let fastsim_g = theirs.fuel_energy_j / lhv;
    let fastsim_end = soc0 + (theirs.soc_end - theirs.soc_start);
    let dp_g = end.at(fastsim_end).map_err(|e| e.to_string())?;
    let opts = hybrid_ems::SimOptions::default();
    let online = hybrid_ems::with_prepared(pt, &cyc, &t, &opts, |prep| {
        let mut out = Vec::new();
        for (method, label, mut c) in [
            ("ecms", "ECMS", Controller::ecms(s)),
            ("a_ecms", "A-ECMS", Controller::a_ecms(s)),
        ] {
            let r = prep.run(&mut c)?;
            out.push((method, label, r.fuel_g, r.soc_end));
        }
        Ok(out)
    })
    .map_err(|e| e.to_string())?;
    let online = online
        .into_iter()
        .map(|(m, l, g, soc)| Ok((m, l, g, above(g, soc)?)))
        .collect::<Result<Vec<_>, String>>()?;
    Ok(Outcome {
        cycle: name.to_string(),
        fastsim: (fastsim_g, above(fastsim_g, fastsim_end)?),
        dp_g,
        online,
    })
}
