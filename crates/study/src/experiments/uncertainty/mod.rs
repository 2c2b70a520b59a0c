//! What each unknown of the thesis does to each of its numbers: every summary id with a thesis
//! value, rerun under each documented alternative of each unknown, one at a time.
//!
//! The runs are differences: `uncertainty/<id>/<factor>/<alternative>` is the study's own value
//! of `<id>` plus (alternative − as run), both at the uncertainty grid (250 J by default, the
//! study's grid under `--fine`), so a coarse grid's offset cancels; rows without a DP are exact.

experiment!(220, "uncertainty", uncertainty, "What each unknown of the thesis does to each of its numbers");

mod factors;
mod jobs;
mod report;

use super::Ctx;
use crate::row::{Row, Section};
use factors::{Alternative, Factor, Levels, Setup};
use jobs::Job;
use rayon::prelude::*;
use std::collections::BTreeMap;

pub use factors::alternatives;

/// `studies/thesis/uncertainty.json`.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uncertainty {
    /// The DP grid of the uncertainty runs unless `--fine` (the quick study's 1000 J if
    /// coarser).
    coarse_grid_j: f64,
    /// The prefixes of ids with a thesis value the experiment leaves out: an alternative of
    /// another row (the measured CVT map of G.1–G.3), or the Prius paper's numbers.
    exempt: Vec<String>,
    /// The alternatives of each unknown, and what each unknown is.
    factors: Levels,
}

impl Uncertainty {
    /// Whether the experiment leaves `id` out.
    pub fn exempt(&self, id: &str) -> bool {
        self.exempt.iter().any(|p| id.starts_with(p.as_str()))
    }
}

/// One thesis number under every alternative.
#[derive(Debug, Clone)]
pub struct Measured {
    pub id: String,
    pub unit: String,
    pub quantity: String,
    pub ours: f64,
    pub thesis: f64,
    /// (factor, alternative, value).
    pub values: Vec<(Factor, String, f64)>,
}

impl Measured {
    /// The span of a factor's values relative to ours, in per cent (or points for `%` rows).
    pub fn span(&self, f: Factor) -> Option<(f64, f64)> {
        let rel = |v: f64| {
            if self.unit == "%" {
                v - self.ours
            } else {
                (v - self.ours) / self.ours.abs() * 100.0
            }
        };
        let vs: Vec<f64> = self
            .values
            .iter()
            .filter(|(g, _, _)| *g == f)
            .map(|(_, _, v)| rel(*v))
            .collect();
        let lo = vs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = vs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (!vs.is_empty()).then_some((lo, hi))
    }

    /// The thesis relative to ours, as [`Measured::span`].
    pub fn gap(&self) -> f64 {
        if self.unit == "%" {
            self.thesis - self.ours
        } else {
            (self.thesis - self.ours) / self.ours.abs() * 100.0
        }
    }
}

type Task = (usize, Option<usize>);
/// A job's ids and values, or why it failed.
type Values = Result<Vec<(String, f64)>, String>;

/// Every thesis number under each alternative of each unknown, one at a time.
pub fn uncertainty(ctx: &Ctx<'_>, plan: &Uncertainty) -> Result<Section, String> {
    let grid = if ctx.fine {
        ctx.grid_j
    } else {
        ctx.grid_j.max(plan.coarse_grid_j)
    };
    let baseline: BTreeMap<&str, &Row> = ctx
        .baseline
        .iter()
        .filter(|r| r.thesis.is_some() && !plan.exempt(&r.id))
        .map(|r| (r.id.as_str(), r))
        .collect();
    if baseline.is_empty() {
        return Err("no thesis numbers to vary: run it with the other experiments, or with --only into an --out that holds their results".into());
    }
    let jobs: Vec<Job> = jobs::all()?
        .into_iter()
        .filter(|j| !(ctx.quick && j.full_only))
        .collect();
    let mut setups = Vec::new();
    let mut alts: Vec<Vec<(Alternative, Setup)>> = Vec::new();
    for j in &jobs {
        let base = Setup::preset(&j.vehicle, j.toggles)?;
        let mut mine = Vec::new();
        for a in alternatives(&plan.factors, &j.vehicle, &j.toggles)? {
            let s = a.apply(&j.vehicle, &base)?;
            mine.push((a, s));
        }
        setups.push(base);
        alts.push(mine);
    }
    // The alternatives that change nothing (as the study runs it) reuse the job's own run.
    let same = |s: &Setup, b: &Setup| s.vehicle == b.vehicle && s.toggles == b.toggles;
    let mut tasks: Vec<Task> = (0..jobs.len()).map(|i| (i, None)).collect();
    for (i, list) in alts.iter().enumerate() {
        for (k, (a, s)) in list.iter().enumerate() {
            if !same(s, &setups[i]) && a.density_only().is_none() {
                tasks.push((i, Some(k)));
            }
        }
    }
    let results: Vec<(Task, Values)> = tasks
        .par_iter()
        .map(|&(i, k)| {
            let s = k.map_or(&setups[i], |k| &alts[i][k].1);
            ((i, k), jobs::run(&jobs[i], s, grid, ctx.quick))
        })
        .collect();
    let mut got: BTreeMap<Task, Vec<(String, f64)>> = BTreeMap::new();
    for (t, r) in results {
        let (i, k) = t;
        let what = k.map_or("as run".to_owned(), |k| {
            format!("{} {}", alts[i][k].0.factor.name(), alts[i][k].0.name)
        });
        got.insert(
            t,
            r.map_err(|e| format!("{} ({what}): {e}", jobs[i].vehicle))?,
        );
    }
    let mut measured = Vec::new();
    let mut drift = Vec::new();
    for (i, job) in jobs.iter().enumerate() {
        let base = &got[&(i, None)];
        let exact = job
            .grid(ctx.grid_j)
            .is_none_or(|g| run_grid(job, grid) == g);
        for (id, b) in base {
            let Some(row) = baseline.get(id.as_str()) else {
                continue;
            };
            let ours = row.ours;
            if exact && (b - ours).abs() > 1e-9 * ours.abs() + 1e-12 {
                drift.push(format!("{id}: {b} here, {ours} in its experiment"));
            }
            let mut values = Vec::new();
            for (k, (a, s)) in alts[i].iter().enumerate() {
                let v = if same(s, &setups[i]) {
                    ours
                } else if let Some(rho) = a.density_only() {
                    // The same run: litres are grams over the density.
                    if row.unit == "l/100km" {
                        ours * density(&setups[i]) / rho
                    } else {
                        ours
                    }
                } else {
                    let alt = got[&(i, Some(k))].iter().find(|(x, _)| x == id);
                    ours + alt.map_or(f64::NAN, |(_, v)| v - b)
                };
                values.push((a.factor, a.name.clone(), v));
            }
            measured.push(Measured {
                id: id.clone(),
                unit: row.unit.clone(),
                quantity: row.quantity.clone(),
                ours,
                thesis: row.thesis.unwrap_or(f64::NAN),
                values,
            });
        }
    }
    if !drift.is_empty() {
        return Err(format!(
            "the uncertainty's jobs no longer compute their experiments' numbers:\n  {}",
            drift.join("\n  ")
        ));
    }
    let missing: Vec<&str> = baseline
        .keys()
        .filter(|id| !measured.iter().any(|m| m.id == **id))
        .copied()
        .collect();
    report::section(ctx, (grid, &plan.factors), &measured, &missing, tasks.len())
}

/// The fuel density a setup's engine burns at (the engine kinds' default where unset).
fn density(s: &Setup) -> f64 {
    s.vehicle["engine"]["fuel_density_kg_l"]
        .as_f64()
        .unwrap_or(0.745)
}

/// The grid a job runs at in this experiment.
fn run_grid(job: &Job, grid_j: f64) -> f64 {
    match &job.kind {
        jobs::Kind::Dp {
            grid_j: Some(g), ..
        } => g.max(grid_j),
        jobs::Kind::Dp { grid_j: None, .. }
        | jobs::Kind::Conventional { .. }
        | jobs::Kind::Traction(_)
        | jobs::Kind::PowerSplit(_)
        | jobs::Kind::TorqueSplit(_) => grid_j,
    }
}

/// The rows of the uncertainty experiment (`uncertainty/<id>/<factor>/<alternative>`).
pub fn rows(measured: &[Measured]) -> Vec<Row> {
    let mut out = Vec::new();
    for m in measured {
        for (f, alt, v) in &m.values {
            out.push(Row::other(
                format!("uncertainty/{}/{}/{alt}", m.id, f.name()),
                &format!("{} ({} {alt})", m.quantity, f.name()),
                &m.unit,
                *v,
            ));
        }
    }
    out
}
