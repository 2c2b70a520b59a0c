//! The strategy comparison: DP, PMP, ECMS, A-ECMS and rule-based controllers on six cycles,
//! each measured against the DP two ways (the thesis's SOC correction, and exactly: the DP
//! re-solved to end at the SOC the run ended at).

use super::Ctx;
use super::{cycle, dp_with, toggles};
use crate::bars;
use crate::row::{Row, Section};
use drivetrain::{OperatingPoint, Powertrain};
use rayon::prelude::*;

/// One vehicle of the comparison and the built-in rule-based controllers it is driven with
/// (name for `controller_by_name_or_path`, label). The optimisers DP, PMP, ECMS and A-ECMS
/// run on every vehicle. Another vehicle is one more line here.
pub struct Entry {
    /// Preset name.
    pub preset: &'static str,
    /// Short name for the figure.
    pub short: &'static str,
    /// In the default study (else only under `--fine`, to keep the default study short).
    pub by_default: bool,
    /// Built-in controllers: (name, label).
    pub controllers: &'static [(&'static str, &'static str)],
}

/// The vehicles compared.
pub const VEHICLES: &[Entry] = &[
    Entry {
        preset: "civic_ima_mt",
        short: "IMA",
        by_default: true,
        controllers: &[
            ("torque-split", "torque split (derived on NEDC)"),
            ("power-split", "power split (thesis §6.1)"),
            ("honda-ima", "Honda IMA (App. C)"),
        ],
    },
    Entry {
        preset: "prius_ths",
        short: "Prius",
        // Its step models (the engine speed searched per battery power) make each ECMS run
        // some ten times the IMA's: PMP alone takes about 15 s of CPU over the six cycles.
        by_default: false,
        controllers: &[("ths", "THS (ADVISOR PTC_PRIUS_JPN)")],
    },
];

/// The cycles, in table order; the car cannot follow US06 everywhere, so every method
/// drives it best effort (as the robustness rows do).
const CYCLES: [&str; 6] = ["nedc", "ftp75", "udds", "hwfet", "wltc_3b", "us06"];
/// PMP: the costate bracket (g/J) and the |ΔSOC| the shooting accepts.
const PMP_S_MAX: f64 = 1e-3;
const PMP_SOC_TOL: f64 = 0.002;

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

/// The grid of the comparison's DP: the study's (100 J), 50 J under `--fine`.
fn grid_j(ctx: &Ctx<'_>) -> f64 {
    if ctx.fine {
        50.0
    } else {
        ctx.grid_j
    }
}

fn cycles_for(ctx: &Ctx<'_>) -> &'static [&'static str] {
    if ctx.quick {
        &CYCLES[..1]
    } else {
        &CYCLES
    }
}

/// Every method on one cycle: the DP, then each controller against it.
fn one_cycle(
    car: &Powertrain,
    entry: &Entry,
    name: &str,
    (s_nedc, nedc): (f64, &problem::Run),
    grid: f64,
) -> Result<Vec<Outcome>, String> {
    let t = toggles("V")?;
    let best_effort = name == "us06";
    let cyc = cycle(name)?;
    let solved;
    let dp = if name == "nedc" {
        nedc
    } else {
        solved = dp_with(car, &cyc, t, grid, "V", best_effort)?;
        &solved
    };
    let end = rules::dp_fuel_by_end_soc(dp).map_err(|e| e.to_string())?;
    let dp_g = dp.result.fuel_g;
    let (starts, engine_s) = engine_use(&dp.points);
    let mut out = vec![Outcome {
        method: "dp".into(),
        label: format!("DP ({grid} J)"),
        fuel_g: dp_g,
        fuel_l_per_100km: dp.result.fuel_l_per_100km,
        delta_soc: dp.result.soc_end - dp.result.soc_start,
        starts,
        engine_s,
        vs_corrected: 0.0,
        vs_exact: Some(0.0),
        unmet_kj: dp.result.unmet_energy_j / 1e3,
        fallbacks: 0,
    }];
    let layout = car.layout(&t, drivetrain::GearMode::Cycle);
    let opts = rules::SimOptions {
        best_effort,
        ..Default::default()
    };
    let prep =
        rules::Prepared::new(car, layout.as_ref(), &cyc, &opts).map_err(|e| e.to_string())?;
    let pmp = rules::pmp(&prep, PMP_S_MAX, PMP_SOC_TOL).map_err(|e| format!("PMP: {e}"))?;
    let mut runs: Vec<(String, String, rules::RuleRun)> =
        vec![("pmp".into(), "PMP (costate shot per cycle)".into(), pmp.run)];
    let mut ecms = rules::Ecms {
        equivalence_g_per_j: s_nedc,
    };
    let mut a_ecms = rules::AEcms::new(s_nedc);
    for (id, label, c) in [
        (
            "ecms",
            "ECMS (s from the NEDC DP)",
            &mut ecms as &mut dyn rules::Controller,
        ),
        ("a_ecms", "A-ECMS (s0 from the NEDC DP)", &mut a_ecms),
    ] {
        runs.push((
            id.into(),
            label.into(),
            prep.run(c).map_err(|e| e.to_string())?,
        ));
    }
    for (ctl, label) in entry.controllers {
        let mut c = rules::controller_by_name_or_path(ctl).map_err(|e| e.to_string())?;
        let r = prep.run(c.as_mut()).map_err(|e| format!("{ctl}: {e}"))?;
        runs.push((ctl.replace('-', "_"), (*label).into(), r));
    }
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
    Ok(out)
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
    entry: &Entry,
    grid: f64,
    s: &mut Section,
    fig: &mut Figure,
) -> Result<(), String> {
    let car = ctx.car(entry.preset)?;
    let nedc = dp_with(&car, &cycle("nedc")?, toggles("V")?, grid, "V", false)?;
    let s_nedc = rules::equivalence_from_dp(&nedc).map_err(|e| e.to_string())?;
    s.notes.push(format!(
        "{}: ECMS s = A-ECMS s₀ = {s_nedc:.4e} g/J, the DP costate on NEDC (central difference over ±{} SOC of the DP ending there); A-ECMS gains k_p = 10, k_i = 0.02 /s (the defaults).",
        entry.preset,
        rules::COSTATE_DELTA_SOC
    ));
    let results: Vec<(&str, Result<Vec<Outcome>, String>)> = cycles_for(ctx)
        .par_iter()
        .map(|name| (*name, one_cycle(&car, entry, name, (s_nedc, &nedc), grid)))
        .collect();
    let mut table = String::from(
        "| cycle | method | fuel g | fuel l/100 km | ΔSOC | engine starts | engine on s | vs DP corrected | vs DP exact | fallbacks |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut same_engine_use = true;
    for (name, res) in results {
        let outcomes = match res {
            Ok(o) => o,
            Err(e) => {
                s.notes
                    .push(format!("{} on {name}: not run: {e}", entry.preset));
                continue;
            }
        };
        fig.groups.push(if VEHICLES.len() > 1 {
            format!("{} {name}", entry.short)
        } else {
            name.to_string()
        });
        same_engine_use &= outcomes
            .windows(2)
            .all(|w| (w[0].starts, w[0].engine_s) == (w[1].starts, w[1].engine_s));
        for o in &outcomes {
            push_rows(&mut s.rows, entry.preset, name, o);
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

pub fn strategies(ctx: &Ctx<'_>) -> Result<Section, String> {
    let grid = grid_j(ctx);
    let mut s = Section {
        what: format!(
            "Energy-management methods side by side on model V: the DP optimum ({grid} J grid{}), PMP (constant costate shot on each cycle to end at the start SOC), ECMS with s and A-ECMS with s₀ set to the DP costate on NEDC and used unchanged on every cycle, and the rule-based controllers. Each is measured against the DP two ways: `vs_dp_corrected`, the thesis's SOC correction (ΔE priced at the fig.-6.4 charging point) against the charge-sustaining DP; `vs_dp_exact`, the raw fuel against the DP solved to end at the SOC the run ended at (no price involved). The controllers choose machine powers continuously, the DP on its grid, so a controller may come out slightly below the DP. US06 is driven best effort by every method (the car cannot follow it at three steps).",
            if ctx.fine { ", `--fine`" } else { "; 50 J under `--fine`" }
        ),
        ..Section::default()
    };
    let mut fig = Figure::default();
    for entry in VEHICLES.iter().filter(|e| e.by_default || ctx.fine) {
        one_vehicle(ctx, entry, grid, &mut s, &mut fig)?;
    }
    let skipped: Vec<&str> = VEHICLES
        .iter()
        .filter(|e| !(e.by_default || ctx.fine))
        .map(|e| e.preset)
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

fn push_rows(rows: &mut Vec<Row>, vehicle: &str, cycle: &str, o: &Outcome) {
    let id = |what: &str| format!("strategies/{vehicle}/{cycle}/{}/{what}", o.method);
    rows.push(Row::fuel(id("fuel"), o.fuel_l_per_100km, None));
    rows.push(Row::other(
        id("delta_soc"),
        "SOC end − start",
        "-",
        o.delta_soc,
        None,
    ));
    rows.push(Row::other(
        id("engine_starts"),
        "engine starts",
        "-",
        o.starts as f64,
        None,
    ));
    rows.push(Row::other(
        id("engine_on"),
        "engine run time",
        "s on",
        o.engine_s as f64,
        None,
    ));
    if o.method != "dp" {
        rows.push(Row::other(
            id("vs_dp_corrected"),
            "SOC-corrected fuel above DP",
            "%",
            o.vs_corrected * 100.0,
            None,
        ));
        if let Some(x) = o.vs_exact {
            rows.push(Row::other(
                id("vs_dp_exact"),
                "fuel above the DP ending at the same SOC",
                "%",
                x * 100.0,
                None,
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
