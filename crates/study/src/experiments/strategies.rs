//! The strategy comparison: DP, PMP, ECMS, A-ECMS and rule-based controllers on six cycles,
//! each measured against the DP two ways (the thesis's SOC correction, and exactly: the DP
//! re-solved to end at the SOC the run ended at); the vehicles, controllers, cycles and
//! settings are those of `studies/thesis/strategies.json`.

experiment!(210, "strategies", strategies, "Strategy comparison: DP, PMP, ECMS, A-ECMS and rules on six cycles");

use super::{cycle, dp_with, named, toggles, Ctx};
use crate::bars;
use crate::row::{Row, Section};
use crate::targets;
use hybrid_ems::{OperatingPoint, Powertrain};
use rayon::prelude::*;
use serde::Deserialize;

/// `studies/thesis/strategies.json`: the vehicles, cycles and settings of the comparison.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Strategies {
    /// The vehicles compared; another vehicle is one more entry.
    vehicles: Vec<Vehicle>,
    /// The model.
    model: String,
    /// The cycles, in table order, and those of `--quick`.
    cycles: Vec<String>,
    quick_cycles: Vec<String>,
    /// The cycles the car cannot follow everywhere: every method drives them best effort
    /// (as the robustness rows do).
    best_effort: Vec<String>,
    /// The cycle whose DP costate sets ECMS's s and A-ECMS's s₀ (used unchanged on every
    /// cycle).
    costate_cycle: String,
    /// The DP grid under `--fine` (else the study's).
    fine_grid_j: f64,
    /// PMP: the costate bracket (g/J) and the |ΔSOC| the shooting accepts.
    pmp_costate_max_g_per_j: f64,
    pmp_soc_tolerance: f64,
}

/// One vehicle of the comparison and the built-in rule-based controllers it is driven with.
/// The optimisers DP, PMP, ECMS and A-ECMS run on every vehicle.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Preset name.
    preset: String,
    /// Short name for the figure.
    short: String,
    /// In the default study (else only under `--fine`, to keep the default study short).
    by_default: bool,
    /// Built-in controllers.
    controllers: Vec<Controller>,
}

/// A built-in controller of a [`Vehicle`].
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Controller {
    /// Its name for `controller_by_name_or_path`.
    name: String,
    /// Its label in the table and the figure.
    label: String,
}

/// One method on one cycle.
struct Outcome {
    method: String,
    label: String,
    fuel_g: f64,
    fuel_l_per_100km: f64,
    delta_soc: f64,
    starts: usize,
    engine_s: usize,
    vs_corrected: f64,
    vs_exact: Option<f64>,
    unmet_kj: f64,
    fallbacks: usize,
}

/// Engine starts (off → on between steps) and seconds with the engine on.
fn engine_use(points: &[OperatingPoint]) -> (usize, usize) {
    let starts = points
        .windows(2)
        .filter(|w| !w[0].engine_on && w[1].engine_on)
        .count();
    (starts, points.iter().filter(|p| p.engine_on).count())
}

/// The grid of the comparison's DP: the study's (100 J), finer under `--fine`.
fn grid_j(ctx: &Ctx<'_>, plan: &Strategies) -> f64 {
    if ctx.fine {
        plan.fine_grid_j
    } else {
        ctx.grid_j
    }
}

/// Every method on one cycle, and the SOC-corrected gap of ECMS at the cycle's own costate
/// (or why that run could not drive the cycle).
type CycleOutcome = Result<(Vec<Outcome>, Result<f64, String>), String>;

/// Every method on one cycle: the DP, then each controller against it; and, for the targets
/// table only, ECMS at this cycle's own DP costate: its SOC-corrected gap to the DP.
fn one_cycle(
    car: &Powertrain,
    (plan, entry): (&Strategies, &Vehicle),
    name: &str,
    (s_nedc, nedc): (f64, &hybrid_ems::DpRun),
    grid: f64,
) -> CycleOutcome {
    let m = plan.model.as_str();
    let t = toggles(m)?;
    let best_effort = plan.best_effort.iter().any(|c| c == name);
    let cyc = cycle(name)?;
    let solved;
    let dp = if name == plan.costate_cycle {
        nedc
    } else {
        solved = dp_with(car, &cyc, t, grid, m, best_effort)?;
        &solved
    };
    let end = hybrid_ems::dp_fuel_by_end_soc(dp).map_err(|e| e.to_string())?;
    let dp_g = dp.result().fuel_g;
    let (starts, engine_s) = engine_use(dp.points());
    let mut out = vec![Outcome {
        method: "dp".into(),
        label: format!("DP ({grid} J)"),
        fuel_g: dp_g,
        fuel_l_per_100km: dp.result().fuel_l_per_100km,
        delta_soc: dp.result().soc_end - dp.result().soc_start,
        starts,
        engine_s,
        vs_corrected: 0.0,
        vs_exact: Some(0.0),
        unmet_kj: dp.result().unmet_energy_j / 1e3,
        fallbacks: 0,
    }];
    let opts = hybrid_ems::SimOptions {
        best_effort,
        ..Default::default()
    };
    let (runs, own_gap) = hybrid_ems::with_prepared(car, &cyc, &t, &opts, |prep| {
        Ok(online_runs(prep, (plan, entry), &end, s_nedc, dp_g))
    })
    .map_err(|e| e.to_string())??;
    for (method, label, r) in runs {
        let (starts, engine_s) = engine_use(&r.points);
        out.push(Outcome {
            method,
            label,
            fuel_g: r.fuel_g,
            fuel_l_per_100km: r.fuel_l_per_100km,
            delta_soc: r.delta_soc,
            starts,
            engine_s,
            vs_corrected: r.fuel_corrected_g / dp_g - 1.0,
            vs_exact: end.at(r.soc_end).ok().map(|d| r.fuel_g / d - 1.0),
            unmet_kj: r.unmet_energy_j / 1e3,
            fallbacks: r.fallback_steps,
        });
    }
    Ok((out, own_gap))
}

/// A controller's run with its id and its label in the report.
type Labelled = (String, String, hybrid_ems::RuleRun);

/// The online controllers' runs on one prepared cycle: PMP shot on it, ECMS and A-ECMS priced
/// by the NEDC DP, the plan's controllers; and the gap of ECMS at this cycle's own DP costate.
fn online_runs(
    prep: &hybrid_ems::PreparedRuns<'_>,
    (plan, entry): (&Strategies, &Vehicle),
    end: &hybrid_ems::DpEndFuel,
    s_nedc: f64,
    dp_g: f64,
) -> Result<(Vec<Labelled>, Result<f64, String>), String> {
    let (s_max, soc_tol) = (plan.pmp_costate_max_g_per_j, plan.pmp_soc_tolerance);
    let pmp = prep.pmp(s_max, soc_tol).map_err(|e| format!("PMP: {e}"))?;
    let mut runs: Vec<Labelled> = vec![("pmp".into(), "PMP (costate shot per cycle)".into(), pmp.run)];
    let own_s = end
        .price(hybrid_ems::COSTATE_DELTA_SOC)
        .map_err(|e| e.to_string())?;
    // A constant s below what the cycle needs empties the battery, and the car may then
    // be unable to follow it (the Prius on WLTC 3b): that run alone is noted, not the cycle.
    let own_gap = prep
        .run(&mut hybrid_ems::Controller::ecms(own_s))
        .map(|r| r.fuel_corrected_g / dp_g - 1.0)
        .map_err(|e| format!("ECMS at this cycle's own DP costate (s = {own_s:.4e} g/J): {e}"));
    for (id, label, mut c) in [
        ("ecms", "ECMS (s from the NEDC DP)", hybrid_ems::Controller::ecms(s_nedc)),
        (
            "a_ecms",
            "A-ECMS (s0 from the NEDC DP)",
            hybrid_ems::Controller::a_ecms(s_nedc),
        ),
    ] {
        runs.push((
            id.into(),
            label.into(),
            prep.run(&mut c).map_err(|e| e.to_string())?,
        ));
    }
    for ctl in &entry.controllers {
        let mut c = named(&ctl.name)?;
        let r = prep
            .run(&mut c)
            .map_err(|e| format!("{}: {e}", ctl.name))?;
        runs.push((ctl.name.replace('-', "_"), ctl.label.clone(), r));
    }
    Ok((runs, own_gap))
}

/// The figure's bars: one group per (vehicle, cycle), one series per method.
#[derive(Default)]
struct Figure {
    groups: Vec<String>,
    series: Vec<(String, Vec<Option<f64>>)>,
}

impl Figure {
    /// `value` for method `label` in the last group.
    fn bar(&mut self, label: &str, value: Option<f64>) {
        let g = self.groups.len().saturating_sub(1);
        let i = match self.series.iter().position(|(l, _)| l == label) {
            Some(i) => i,
            None => {
                self.series.push((label.to_string(), Vec::new()));
                self.series.len() - 1
            }
        };
        let bars = &mut self.series[i].1;
        bars.resize(g + 1, None);
        bars[g] = value;
    }
}

/// Every cycle for one vehicle: rows, the vehicle's table, its notes and its bars.
fn one_vehicle(
    ctx: &Ctx<'_>,
    (plan, entry): (&Strategies, &Vehicle),
    grid: f64,
    (s, measured): (&mut Section, &mut Vec<(String, f64)>),
    fig: &mut Figure,
) -> Result<(), String> {
    let car = ctx.car(&entry.preset)?;
    let m = plan.model.as_str();
    let nedc = dp_with(
        &car,
        &cycle(&plan.costate_cycle)?,
        toggles(m)?,
        grid,
        m,
        false,
    )?;
    let s_nedc = hybrid_ems::equivalence_from_dp(&nedc).map_err(|e| e.to_string())?;
    s.notes.push(format!(
        "{}: ECMS s = A-ECMS s₀ = {s_nedc:.4e} g/J, the DP costate on NEDC (central difference over ±{} SOC of the DP ending there); A-ECMS gains k_p = 10, k_i = 0.02 /s (the defaults).",
        entry.preset,
        hybrid_ems::COSTATE_DELTA_SOC
    ));
    let results: Vec<(&str, CycleOutcome)> = ctx
        .pick(&plan.cycles, &plan.quick_cycles)
        .par_iter()
        .map(|name| {
            let res = one_cycle(&car, (plan, entry), name, (s_nedc, &nedc), grid);
            (name.as_str(), res)
        })
        .collect();
    let mut table = String::from(
        "| cycle | method | fuel g | fuel l/100 km | ΔSOC | engine starts | engine on s | vs DP corrected | vs DP exact | fallbacks |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut same_engine_use = true;
    for (name, res) in results {
        let outcomes = match res {
            Ok((o, own_gap)) => {
                match own_gap {
                    Ok(gap) => measured.push((
                        format!(
                            "strategies/{}/{name}/ecms_own_costate/vs_dp_corrected",
                            entry.preset
                        ),
                        gap * 100.0,
                    )),
                    Err(e) => s
                        .notes
                        .push(format!("{} on {name}: not run: {e}", entry.preset)),
                }
                o
            }
            Err(e) => {
                s.notes
                    .push(format!("{} on {name}: not run: {e}", entry.preset));
                continue;
            }
        };
        fig.groups.push(if plan.vehicles.len() > 1 {
            format!("{} {name}", entry.short)
        } else {
            name.to_string()
        });
        same_engine_use &= outcomes
            .windows(2)
            .all(|w| (w[0].starts, w[0].engine_s) == (w[1].starts, w[1].engine_s));
        for o in &outcomes {
            push_rows(&mut s.rows, &entry.preset, name, o);
            table.push_str(&table_line(name, o));
            if o.unmet_kj > 0.0 {
                s.notes.push(format!(
                    "{} on {name}, {}: {:.1} kJ of the demand unmet (best effort).",
                    entry.preset, o.label, o.unmet_kj
                ));
            }
            if o.method != "dp" {
                fig.bar(&o.label, o.vs_exact.map(|x| x * 100.0));
            }
        }
    }
    s.notes.push(format!("{}:\n\n{table}", entry.preset));
    if same_engine_use {
        s.notes.push(format!("{}: in this model the engine runs whenever the car moves and stops at standstill under every method, so engine starts and run time agree across methods on every cycle.", entry.preset));
    }
    Ok(())
}

/// DP, PMP, ECMS, A-ECMS and the rule-based controllers on every cycle, against the DP.
pub fn strategies(ctx: &Ctx<'_>, plan: &Strategies) -> Result<Section, String> {
    let grid = grid_j(ctx, plan);
    let mut s = Section {
        what: format!(
            "Energy-management methods side by side on model V: the DP optimum ({grid} J grid{}), PMP (constant costate shot on each cycle to end at the start SOC), ECMS with s and A-ECMS with s₀ set to the DP costate on NEDC and used unchanged on every cycle, and the rule-based controllers. Each is measured against the DP two ways: `vs_dp_corrected`, the thesis's SOC correction (ΔE priced at the fig.-6.4 charging point) against the charge-sustaining DP; `vs_dp_exact`, the raw fuel against the DP solved to end at the SOC the run ended at (no price involved). The controllers choose machine powers continuously, the DP on its grid, so a controller may come out slightly below the DP. US06 is driven best effort by every method (the car cannot follow it at three steps).",
            if ctx.fine { ", `--fine`" } else { "; 50 J under `--fine`" }
        ),
        ..Section::default()
    };
    let mut fig = Figure::default();
    let mut measured = Vec::new();
    for entry in plan.vehicles.iter().filter(|e| e.by_default || ctx.fine) {
        one_vehicle(ctx, (plan, entry), grid, (&mut s, &mut measured), &mut fig)?;
    }
    for entry in plan.vehicles.iter().filter(|e| e.by_default || ctx.fine) {
        if let Some(note) = constant_s_note(&s.rows, &entry.preset) {
            s.notes.push(note);
        }
    }
    measured.extend(s.rows.iter().map(|r| (r.id.clone(), r.ours)));
    s.notes.extend(targets::note("strategies", &measured)?);
    let skipped: Vec<&str> = plan
        .vehicles
        .iter()
        .filter(|e| !(e.by_default || ctx.fine))
        .map(|e| e.preset.as_str())
        .collect();
    if !skipped.is_empty() {
        s.notes.push(format!(
            "Only under `--fine`: {} (slower step models).",
            skipped.join(", ")
        ));
    }
    let n = fig.groups.len();
    for (_, v) in &mut fig.series {
        v.resize(n, None);
    }
    let file = "strategies_vs_dp.svg";
    bars::grouped(
        &ctx.figures_dir.join(file),
        "Fuel above the DP ending at the same SOC",
        "% above DP (exact)",
        &fig.groups,
        &fig.series,
    )?;
    s.figures.push((
        file.into(),
        format!("Raw fuel of each method above the DP optimum ({grid} J) re-solved to end at the SOC the method ended at"),
    ));
    Ok(s)
}

/// What a constant s does, said beside A-ECMS: the cycle where ECMS (s from the NEDC DP)
/// ends farthest from its start SOC, its end on NEDC, and the farthest A-ECMS ends.
fn constant_s_note(rows: &[Row], preset: &str) -> Option<String> {
    let worst = |method: &str| {
        rows.iter()
            .filter_map(|r| {
                let rest = r.id.strip_prefix(&format!("strategies/{preset}/"))?;
                let cycle = rest.strip_suffix(&format!("/{method}/delta_soc"))?;
                Some((cycle.to_owned(), r.ours))
            })
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
    };
    let (ecms_cycle, ecms) = worst("ecms")?;
    let (_, a_ecms) = worst("a_ecms")?;
    let on_nedc = rows
        .iter()
        .find(|r| r.id == format!("strategies/{preset}/nedc/ecms/delta_soc"))
        .map_or_else(String::new, |r| format!(" (on NEDC, where s was priced, {:+.3})", r.ours));
    Some(format!(
        "{preset}: ECMS with a constant s, the NEDC DP's costate, does not hold the charge: it ends {ecms_cycle} at ΔSOC {ecms:+.3}{on_nedc}, and the SOC correction carries the difference. A-ECMS exists to fix that: with its speed-dependent SOC target it ends every cycle here within |ΔSOC| ≤ {:.3}.",
        a_ecms.abs()
    ))
}

fn push_rows(rows: &mut Vec<Row>, vehicle: &str, cycle: &str, o: &Outcome) {
    let id = |what: &str| format!("strategies/{vehicle}/{cycle}/{}/{what}", o.method);
    rows.push(Row::fuel(id("fuel"), o.fuel_l_per_100km));
    rows.push(Row::other(
        id("delta_soc"),
        "SOC end − start",
        "-",
        o.delta_soc,
    ));
    rows.push(Row::other(
        id("engine_starts"),
        "engine starts",
        "-",
        o.starts as f64,
    ));
    rows.push(Row::other(
        id("engine_on"),
        "engine run time",
        "s on",
        o.engine_s as f64,
    ));
    if o.method != "dp" {
        rows.push(Row::other(
            id("vs_dp_corrected"),
            "SOC-corrected fuel above DP",
            "%",
            o.vs_corrected * 100.0,
        ));
        if let Some(x) = o.vs_exact {
            rows.push(Row::other(
                id("vs_dp_exact"),
                "fuel above the DP ending at the same SOC",
                "%",
                x * 100.0,
            ));
        }
    }
}

fn table_line(cycle: &str, o: &Outcome) -> String {
    format!(
        "| {cycle} | {} | {:.1} | {:.3} | {:+.3} | {} | {} | {:+.2} % | {} | {} |\n",
        o.label,
        o.fuel_g,
        o.fuel_l_per_100km,
        o.delta_soc,
        o.starts,
        o.engine_s,
        o.vs_corrected * 100.0,
        o.vs_exact
            .map_or_else(|| "–".to_string(), |x| format!("{:+.2} %", x * 100.0)),
        o.fallbacks
    )
}
