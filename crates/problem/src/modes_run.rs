//! Solving the problem with engine and gear states, and what its optimum did: starts,
//! shifts, time in each state, fuel and penalties.

use crate::build::{build, ProblemError, Spec};
use crate::modes::{class_point, mode_row, Found, ModeSet, ModeSpec, MAX_MODES};
use crate::optimize::{finish, OptimizeError, Run};
use cycles::Cycle;
use drivetrain::{GearMode, Powertrain};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeSet;
use std::time::Instant;

/// What the mode states did on the optimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeSummary {
    /// Engine starts (off → on between consecutive steps).
    pub engine_starts: usize,
    /// Gear changes: of the held gear with a gear state, else of the engaged gear between
    /// steps in gear (neutral steps skipped).
    pub gear_shifts: usize,
    /// Seconds with the engine on.
    pub engine_on_s: f64,
    /// Seconds with the engine off.
    pub engine_off_s: f64,
    /// Seconds in each engaged gear ("0": neutral, clutch open).
    pub gear_s: std::collections::BTreeMap<String, f64>,
    /// Fuel of the optimum (g): the move costs.
    pub fuel_g: f64,
    /// Start penalties (g equivalent): starts × start cost.
    pub start_penalty_g: f64,
    /// Shift penalties (g equivalent): shifts × shift cost.
    pub shift_penalty_g: f64,
    /// The DP's total: fuel plus penalties.
    pub total_cost_g: f64,
    /// Number of DP modes (engine sub-modes × gears).
    pub n_modes: usize,
    /// The mode settings.
    pub settings: ModeSpec,
}

/// A solved mode problem: the run (its `result.fuel_g` the fuel alone) and the states.
#[derive(Debug, Clone)]
pub struct ModeRun {
    /// Problem, solution (states and controls), points and summary, as a one-state run.
    pub run: Run,
    /// Engine on at each step (the point's).
    pub engine_on: Vec<bool>,
    /// The held gear at each step (0 without a gear state).
    pub gear_state: Vec<u8>,
    /// What the states did.
    pub modes: ModeSummary,
}

/// The gears the cycle's steps may be held in, ascending.
fn gear_set(layout: &dyn drivetrain::Layout, cycle: &Cycle) -> BTreeSet<u8> {
    (0..cycle.n_steps())
        .into_par_iter()
        .map(|k| {
            let step = layout.step(cycle, k);
            let gears: BTreeSet<u8> = step
                .gears()
                .iter()
                .filter_map(|s| s.view().ok().map(|v| v.gear))
                .collect();
            gears
        })
        .reduce(BTreeSet::new, |mut a, b| {
            a.extend(b);
            a
        })
}

fn check(car: &Powertrain, spec: &Spec, m: &ModeSpec) -> Result<(), ProblemError> {
    if let Some(e) = &m.engine {
        let bad = |field, value| ProblemError::Setting {
            field,
            rule: "must be finite, >= 0 and at most 1000 (g; s)",
            value,
        };
        if !(e.start_cost_g.is_finite() && (0.0..=1000.0).contains(&e.start_cost_g)) {
            return Err(bad("start_cost_g", e.start_cost_g));
        }
        for (f, v) in [("min_on_s", e.min_on_steps), ("min_off_s", e.min_off_steps)] {
            if v > 60 {
                return Err(ProblemError::Setting {
                    field: f,
                    rule: "must be at most 60 s",
                    value: v as f64,
                });
            }
        }
    }
    if let Some(g) = &m.gear {
        if !(g.shift_cost_g.is_finite() && (0.0..=1000.0).contains(&g.shift_cost_g)) {
            return Err(ProblemError::Setting {
                field: "shift_cost_g",
                rule: "must be finite, >= 0 and at most 1000 g",
                value: g.shift_cost_g,
            });
        }
        if spec.gear != GearMode::Optimal {
            return Err(ProblemError::Cycle(
                "a gear state chooses the gears: it needs --gear optimal".into(),
            ));
        }
    }
    let _ = car;
    Ok(())
}

/// The modes of `mspec` on `cycle` and the size of the run, checked: its settings, at most
/// [`MAX_MODES`] modes, at most [`MAX_GRID_BYTES`](crate::MAX_GRID_BYTES) of memory.
pub(crate) fn plan(
    car: &Powertrain,
    cycle: &Cycle,
    spec: &Spec,
    mspec: &ModeSpec,
) -> Result<(ModeSet, crate::GridSize), ProblemError> {
    check(car, spec, mspec)?;
    let layout = car.layout(&spec.toggles, spec.gear);
    let gears: Vec<u8> = match mspec.gear {
        Some(_) => {
            let prepared = layout
                .prepare_cycle(cycle)
                .map_err(|e| ProblemError::Cycle(e.to_string()))?;
            gear_set(layout.as_ref(), &prepared).into_iter().collect()
        }
        None => Vec::new(),
    };
    if mspec.gear.is_some() && gears.is_empty() {
        return Err(ProblemError::Cycle(format!(
            "{} has no gears to hold: a gear state needs a stepped gearbox",
            car.name()
        )));
    }
    let modes = ModeSet::new(mspec, gears);
    if modes.graph.n_modes() > MAX_MODES {
        return Err(ProblemError::Setting {
            field: "modes",
            rule: "engine sub-modes x gears must be at most 1200",
            value: modes.graph.n_modes() as f64,
        });
    }
    let size = crate::size::modes_size(car, cycle, spec, &modes)?;
    let size = crate::size::refuse_too_big(size)?;
    Ok((modes, size))
}

/// The DP optimum with the engine state and/or the gear as states (see the `modes` module);
/// with `ModeSpec::default()` the one-state optimum. `model` labels the result.
pub fn optimize_modes(
    car: &Powertrain,
    cycle: &Cycle,
    spec: &Spec,
    mspec: &ModeSpec,
    model: &str,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<ModeRun, OptimizeError> {
    let t0 = Instant::now();
    let (modes, _) = plan(car, cycle, spec, mspec)?;
    // The one-state problem gives grid, controls and the prepared cycle; its matrix is
    // the free choice's.
    let mut problem = build(car, cycle, spec)?;
    let batt = car
        .battery()
        .ok_or_else(|| ProblemError::NotHybrid(car.name().to_string()))?;
    let layout = car.layout(&spec.toggles, spec.gear);
    let (n_t, n_u, soc0) = (
        problem.cycle.n_steps(),
        problem.controls_w.len(),
        batt.soc_initial,
    );
    let rows: Vec<_> = (0..n_t)
        .into_par_iter()
        .map(|k| {
            let step = layout.step(&problem.cycle, k);
            mode_row(step.as_ref(), &modes, &problem.controls_w, spec, soc0)
        })
        .collect();
    let mut data = Vec::with_capacity(n_t * modes.n_classes() * n_u);
    let mut found = Vec::with_capacity(n_t);
    for row in rows {
        let (c, f, _) = row.map_err(|source| ProblemError::Infeasible {
            cycle: problem.cycle.name.clone(),
            source,
        })?;
        data.extend(c);
        found.push(f);
    }
    let cost = dp::ModeCost::new(n_t, modes.n_classes(), n_u, data)
        .map_err(|e| ProblemError::Cycle(e.to_string()))?;
    let cost_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let solved = match progress {
        Some(f) => dp::solve_modes_with_progress(&problem.grid, &modes.graph, &cost, f),
        None => dp::solve_modes(&problem.grid, &modes.graph, &cost),
    };
    let sol = solved.map_err(|source| OptimizeError::Solver {
        cycle: problem.cycle.name.clone(),
        source,
    })?;
    let solve_seconds = t1.elapsed().as_secs_f64();
    let class_of = |k: usize| modes.graph.class[sol.modes[k + 1]];
    let points = (0..n_t)
        .map(|k| {
            let step = layout.step(&problem.cycle, k);
            let p_s = problem.controls_w[sol.controls[k]];
            class_point(
                step.as_ref(),
                &modes,
                class_of(k),
                p_s,
                (spec, soc0, found[k]),
            )
            .ok_or_else(|| OptimizeError::Reconstruct {
                cycle: problem.cycle.name.clone(),
                k,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    // Fuel alone, added in step order; the penalties are the rest of the total.
    let fuel_g: f64 = (0..n_t)
        .map(|k| cost.get(k, class_of(k), sol.controls[k]))
        .sum();
    let gear_state: Vec<u8> = (0..n_t)
        .map(|k| {
            modes
                .gears
                .get(modes.class(class_of(k)).1)
                .copied()
                .unwrap_or(0)
        })
        .collect();
    let summary = summarize_modes(&points, &gear_state, mspec, fuel_g, sol.total_cost, &modes);
    let engine_on = points.iter().map(|p| p.engine_on).collect();
    problem
        .unmet
        .retain(|(k, _)| found[*k] == Found::BestEffort);
    let solution = dp::Solution {
        total_cost: fuel_g,
        states: sol.states,
        controls: sol.controls,
    };
    let run = finish(
        car,
        problem,
        solution,
        points,
        model,
        (cost_seconds, solve_seconds),
    );
    Ok(ModeRun {
        run,
        engine_on,
        gear_state,
        modes: summary,
    })
}

fn summarize_modes(
    points: &[drivetrain::OperatingPoint],
    gear_state: &[u8],
    mspec: &ModeSpec,
    fuel_g: f64,
    total_cost_g: f64,
    modes: &ModeSet,
) -> ModeSummary {
    let engine_starts = points
        .windows(2)
        .filter(|w| !w[0].engine_on && w[1].engine_on)
        .count();
    let gear_shifts = if mspec.gear.is_some() {
        gear_state.windows(2).filter(|w| w[0] != w[1]).count()
    } else {
        let engaged: Vec<u8> = points.iter().map(|p| p.gear).filter(|g| *g > 0).collect();
        engaged.windows(2).filter(|w| w[0] != w[1]).count()
    };
    let on = points.iter().filter(|p| p.engine_on).count() as f64;
    let mut gear_s = std::collections::BTreeMap::new();
    for p in points {
        *gear_s.entry(p.gear.to_string()).or_insert(0.0) += 1.0;
    }
    let start_cost = mspec.engine.map_or(0.0, |e| e.start_cost_g);
    let shift_cost = mspec.gear.map_or(0.0, |g| g.shift_cost_g);
    ModeSummary {
        engine_starts,
        gear_shifts,
        engine_on_s: on,
        engine_off_s: points.len() as f64 - on,
        gear_s,
        fuel_g,
        start_penalty_g: engine_starts as f64 * start_cost,
        shift_penalty_g: gear_shifts as f64 * shift_cost,
        total_cost_g,
        n_modes: modes.graph.n_modes(),
        settings: *mspec,
    }
}
