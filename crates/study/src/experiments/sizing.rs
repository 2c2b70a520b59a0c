//! Component sizing: the study's sweep (sweeps/ima_sizing.json), motor power × battery
//! modules for the IMA on NEDC under DP; a heat map of fuel and the Pareto front of fuel
//! against added mass, the thesis's design (10 kW, 20 modules) marked.

experiment!(200, "sizing", sizing, "Component sizing: motor power x battery modules (DP, NEDC)");

use super::Ctx;
use crate::colour_map::{self, MapGrid};
use crate::figures::{chart, Series};
use crate::row::{Row, Section};
use rayon::prelude::*;
use serde::Deserialize;
use serde_json::Value;

/// `studies/thesis/sizing.json`: how much of the sweep file the study runs.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sizing {
    /// The steps of the two axes and the DP grid of the default study, and of `--quick`
    /// (`--fine` runs the file's own full grid).
    default: Coarse,
    quick: Coarse,
    /// The thesis's design on the two axes (motor power in W, battery modules).
    design: [f64; 2],
}

/// A coarser grid of the sweep file's.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Coarse {
    /// The step of the motor-power axis (W).
    motor_step_w: f64,
    /// The step of the battery-modules axis.
    modules_step: f64,
    /// The DP grid.
    grid_j: f64,
}

/// The sweep as the study runs it: the file's full grid under `--fine`; by default a coarser
/// grid of it (`--quick`: coarser still), with a coarser DP.
fn sweep_text(ctx: &Ctx<'_>, plan: &Sizing) -> Result<(String, String), String> {
    let text = SWEEP.to_string();
    if ctx.fine {
        return Ok((
            text,
            "the file's full grid (motor 5–30 kW by 2.5 kW × 10–40 modules by 2), DP at 200 J"
                .into(),
        ));
    }
    let mut v: Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    let c = if ctx.quick {
        &plan.quick
    } else {
        &plan.default
    };
    let (p_step, n_step, grid) = (c.motor_step_w, c.modules_step, c.grid_j);
    v["axes"][0]["range"]["step"] = p_step.into();
    v["axes"][1]["range"]["step"] = n_step.into();
    v["methods"][0]["grid_j"] = grid.into();
    let how = format!(
        "a coarse grid of the file's (motor 5–30 kW by {} kW × 10–40 modules by {n_step}), DP at {grid} J; `--fine` runs the full grid at 200 J",
        p_step / 1000.0
    );
    Ok((v.to_string(), how))
}

/// The study's sizing sweep, `sweeps/ima_sizing.json` (`cargo xtask sweep` runs the same file).
const SWEEP: &str = include_str!("../../../../sweeps/ima_sizing.json");

/// Cell edges around sorted centre values.
fn edges(c: &[f64]) -> Vec<f64> {
    let half = |i: usize| {
        if c.len() > 1 {
            (c[i + 1] - c[i]) / 2.0
        } else {
            1.0
        }
    };
    let mut e = vec![c[0] - half(0)];
    for i in 0..c.len() - 1 {
        e.push((c[i] + c[i + 1]) / 2.0);
    }
    e.push(c[c.len() - 1] + half(c.len().saturating_sub(2)));
    e
}

/// The sizing sweep: a heat map of fuel, the Pareto front against added mass.
pub fn sizing(ctx: &Ctx<'_>, plan: &Sizing) -> Result<Section, String> {
    let (text, how) = sweep_text(ctx, plan)?;
    let dir = crate::outdir::repository().join("sweeps");
    let s = hybrid_ems::Sweep::from_json("sweeps/ima_sizing.json", &text, &dir)
        .map_err(|e| e.to_string())?;
    let results: Vec<hybrid_ems::DesignResult> = (0..s.n_designs())
        .into_par_iter()
        .map(|id| s.run_design(id))
        .collect();
    // Timings left out, so the study writes the same bytes on every run.
    let rows: Vec<hybrid_ems::Row> = results
        .into_iter()
        .flat_map(|r| r.rows)
        .map(|r| hybrid_ems::Row {
            cost_seconds: None,
            solve_seconds: None,
            seconds: 0.0,
            ..r
        })
        .collect();
    let axes: Vec<String> = s.axes();
    let (ps, ns) = match &s.designs() {
        hybrid_ems::Designs::Grid(v) => (v[0].clone(), v[1].clone()),
        hybrid_ems::Designs::List(_) => return Err("sizing: expected a grid".into()),
    };
    let key = |r: &hybrid_ems::Row, a: &str| r.inputs.get(a).copied().unwrap_or(f64::NAN);
    let ok: Vec<&hybrid_ems::Row> = rows
        .iter()
        .filter(|r| r.status == hybrid_ems::Status::Ok)
        .collect();
    let fuel = |r: &hybrid_ems::Row| r.fuel_l_per_100km.unwrap_or(f64::NAN);
    let [design_w, design_n] = plan.design;
    let design = format!("thesis design ({} kW, {design_n} modules)", design_w / 1e3);
    let thesis = ok
        .iter()
        .find(|r| key(r, &axes[0]) == design_w && key(r, &axes[1]) == design_n)
        .ok_or_else(|| format!("sizing: the {design} did not solve"))?;
    let best = ok
        .iter()
        .min_by(|a, b| fuel(a).total_cmp(&fuel(b)))
        .ok_or("sizing: no design solved")?;
    let mut sec = Section {
        what: format!("The sizing sweep `sweeps/ima_sizing.json` (`cargo xtask sweep` runs the same file): the IMA's motor re-rated at equal speed range and its battery built of more or fewer modules in series, DP model V on NEDC, {how}. {} designs, {} solved. A battery weaker than its motor (with the IMA's cells 0.5 kW per module: a P kW motor needs 2P modules to be fed whole) is a valid design: the motor is held, step by step, to what the battery gives or takes; the heat map's rings mark the designs whose optimum drives the battery at its power limit at some step, where the battery is the binding limit.", s.n_designs(), ok.len()),
        ..Section::default()
    };
    sec.rows
        .push(Row::fuel("sizing/thesis_design", fuel(thesis)));
    sec.rows.push(Row::fuel("sizing/best", fuel(best)));
    sec.rows.push(Row::other(
        "sizing/best/motor_kw",
        "motor power of the lowest-fuel design",
        "kW",
        key(best, &axes[0]) / 1e3,
    ));
    sec.rows.push(Row::other(
        "sizing/best/modules",
        "battery modules of the lowest-fuel design",
        "-",
        key(best, &axes[1]),
    ));
    sec.notes.push("Added mass (thesis Appendix D): 6 kg per kW of motor (60 kg for 10 kW), 1.445 kg per module (28.9 kg for 20), counted from the thesis's design and added to the body mass the DP drives. Battery power limits scale with the module count (the same cells, more in series), so the thesis's ±10 kW at 20 modules becomes ±0.5 kW per module.".into());
    // Heat map: fuel over motor power (kW) × modules; refused designs left blank.
    let (lo, hi) = ok
        .iter()
        .map(|r| fuel(r))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
            (a.min(f), b.max(f))
        });
    let pk: Vec<f64> = ps.iter().map(|p| p / 1e3).collect();
    let z: Vec<Vec<Option<f64>>> = ps
        .iter()
        .map(|p| {
            ns.iter()
                .map(|n| {
                    ok.iter()
                        .find(|r| key(r, &axes[0]) == *p && key(r, &axes[1]) == *n)
                        .map(|r| fuel(r))
                })
                .collect()
        })
        .collect();
    let span = (hi - lo).max(1e-3);
    let grid = MapGrid {
        xs: edges(&pk),
        ys: edges(&ns),
        z,
        // The best design a tint, not white, so that it stands apart from refused cells.
        z_range: (lo - 0.2 * span, hi),
        levels: vec![],
        z_label: String::new(),
        format: |v| format!("{v:.2}"),
    }
    .with_levels(&[], "fuel [l/100 km]", |v| format!("{v:.2}"));
    // A design's cell on the map: motor power in kW, modules.
    let cell = |r: &hybrid_ems::Row| (key(r, &axes[0]) / 1e3, key(r, &axes[1]));
    let refused: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.status != hybrid_ems::Status::Ok)
        .map(cell)
        .collect();
    let mark =
        Series::dots(&design, vec![(design_w / 1e3, design_n)]).labelled(vec!["thesis".into()]);
    // Where the battery, not the motor, is the binding limit: the optimum drives the
    // battery at its terminal power limit at some step.
    let bound: Vec<(f64, f64)> = ok
        .iter()
        .filter(|r| r.limits.battery_power_steps > 0)
        .map(|r| cell(r))
        .collect();
    sec.rows.push(Row::other(
        "sizing/battery_bound_designs",
        "designs whose optimum drives the battery at its power limit at some step",
        "-",
        bound.len() as f64,
    ));
    // A legend names only what the map shows.
    let over: Vec<Series> = std::iter::once(mark)
        .chain((!bound.is_empty()).then(|| Series::dots("battery at its power limit", bound)))
        .chain((!refused.is_empty()).then(|| Series::dots("refused by the loader", refused)))
        .collect();
    colour_map::map(
        &ctx.figures_dir.join("sizing_heatmap.svg"),
        "DP fuel on NEDC against motor power and battery modules",
        "motor power [kW]",
        "battery modules",
        &grid,
        &over,
    )?;
    sec.figures.push((
        "sizing_heatmap.svg".into(),
        "Fuel of the DP optimum over the design grid, the designs where the battery binds marked; blank cells are designs the loader refuses"
            .into(),
    ));
    // Pareto front: fuel against added mass.
    let pts: Vec<(f64, f64)> = ok.iter().map(|r| (r.added_mass_kg, fuel(r))).collect();
    let front = hybrid_ems::pareto_front(&pts);
    let labels: Vec<String> = front
        .iter()
        .map(|(m, f)| {
            ok.iter()
                .find(|r| r.added_mass_kg == *m && fuel(r) == *f)
                .map(|r| format!("{:.0} kW/{:.0}", key(r, &axes[0]) / 1e3, key(r, &axes[1])))
                .unwrap_or_default()
        })
        .collect();
    sec.rows.push(Row::other(
        "sizing/pareto_designs",
        "designs on the Pareto front of fuel against added mass",
        "-",
        front.len() as f64,
    ));
    chart(
        &ctx.figures_dir.join("sizing_pareto.svg"),
        "Fuel against added mass: every solved design and the Pareto front",
        "added mass [kg]",
        "fuel [l/100 km]",
        &[
            Series::dots("designs", pts),
            Series::samples("Pareto front (kW / modules)", front).labelled(labels),
            Series::dots(&design, vec![(thesis.added_mass_kg, fuel(thesis))])
                .labelled(vec!["thesis".into()]),
        ],
    )?;
    sec.figures.push((
        "sizing_pareto.svg".into(),
        "Pareto front of fuel against added mass, the thesis's design marked".into(),
    ));
    sec.csv
        .push(("sizing.csv".into(), hybrid_ems::sweep_table_csv(&axes, &rows).map_err(|e| e.to_string())?));
    Ok(sec)
}
