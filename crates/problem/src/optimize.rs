//! Solving the problem and turning the optimal controls back into operating points.

use crate::build::{best_effort, build, query, EmsProblem, ProblemError, Spec};
use cycles::Cycle;
use drivetrain::{summarize, Layout, OperatingPoint, Powertrain, SimResult};
use serde::Serialize;
use std::time::Instant;

/// Grid sizes, as reported.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GridInfo {
    /// States.
    pub n_x: usize,
    /// Controls.
    pub n_u: usize,
    /// Steps.
    pub n_t: usize,
    /// Energy step in J.
    pub step_j: f64,
}

/// What `cargo xtask optimize --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DpResult {
    /// Vehicle.
    pub vehicle: String,
    /// Cycle.
    pub cycle: String,
    /// Model name, as given.
    pub model: String,
    /// Optimal fuel (the DP's total cost).
    pub fuel_g: f64,
    /// Per distance.
    pub fuel_l_per_100km: f64,
    /// Distance.
    pub distance_km: f64,
    /// SOC at the start.
    pub soc_start: f64,
    /// SOC at the end.
    pub soc_end: f64,
    /// Lowest SOC on the way.
    pub soc_min_reached: f64,
    /// Highest SOC on the way.
    pub soc_max_reached: f64,
    /// Seconds to build the cost matrix.
    pub cost_seconds: f64,
    /// Seconds to solve incl. backtracking.
    pub solve_seconds: f64,
    /// Grid.
    pub grid: GridInfo,
    /// Per phase, distances, traction energy and modes of the optimum.
    pub detail: SimResult,
    /// Mean battery efficiency over steps that use the battery (discharge as P_batt/P_s).
    pub mean_battery_efficiency: f64,
    /// Mean motor efficiency over steps where it works.
    pub mean_motor_efficiency: f64,
    /// Steps the car could not follow (best effort only): driven at the most the engine and
    /// the machine give.
    pub unmet_steps: Vec<usize>,
    /// Energy demanded of the power sources but not delivered at those steps (J).
    pub unmet_energy_j: f64,
}

/// A solved run: the problem, the solution and the optimal trajectory.
#[derive(Debug, Clone)]
pub struct Run {
    /// The problem solved.
    pub problem: EmsProblem,
    /// The solver's answer.
    pub solution: dp::Solution,
    /// Operating point of every step on the optimum.
    pub points: Vec<OperatingPoint>,
    /// SOC at every sample (n_steps + 1).
    pub soc: Vec<f64>,
    /// The summary.
    pub result: DpResult,
}

/// Why an optimisation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimizeError {
    /// Building the problem failed.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// A step of the optimal path could not be evaluated again (a finite cost guarantees it
    /// can; this reports a broken invariant instead of panicking).
    #[error("{cycle}: t = {k} s: the optimal control cannot be evaluated again")]
    Reconstruct {
        /// Cycle.
        cycle: String,
        /// Step.
        k: usize,
    },
    /// The solver found no path.
    #[error("{cycle}: {source}")]
    Solver {
        /// Cycle.
        cycle: String,
        /// What the solver said.
        source: dp::DpError,
    },
}

/// The operating point behind control power `p_s` at step `k`, found the way the cost row
/// was: as the model chooses, relaxed if the step needed it; the battery at `soc`.
pub(crate) fn point_on_path(
    layout: &dyn Layout,
    cycle: &Cycle,
    k: usize,
    p_s: f64,
    spec: &Spec,
    soc: f64,
) -> Result<OperatingPoint, OptimizeError> {
    let step = layout.step(cycle, k);
    step.best(p_s, &query(spec, soc, false))
        .or_else(|_| step.best(p_s, &query(spec, soc, true)))
        .or_else(|e| {
            let at_most = |capped: &dyn drivetrain::StepModel| {
                capped.best(p_s, &query(spec, soc, false)).ok()
            };
            match best_effort(step.as_ref(), at_most) {
                Some((p, _)) if spec.best_effort => Ok(p),
                _ => Err(e),
            }
        })
        .map_err(|_| OptimizeError::Reconstruct {
            cycle: cycle.name.clone(),
            k,
        })
}

/// The operating points along a solution (re-evaluated, so every field is filled).
pub fn reconstruct(
    car: &Powertrain,
    problem: &EmsProblem,
    sol: &dp::Solution,
    spec: &Spec,
) -> Result<Vec<OperatingPoint>, OptimizeError> {
    let layout = car.layout(&spec.toggles, spec.gear);
    let soc = car.battery().map_or(0.5, |b| b.soc_initial);
    (0..problem.cycle.n_steps())
        .map(|k| {
            point_on_path(
                layout.as_ref(),
                &problem.cycle,
                k,
                problem.controls_w[sol.controls[k]],
                spec,
                soc,
            )
        })
        .collect()
}

/// Builds, solves and reconstructs. `model` only labels the result.
pub fn optimize_named(
    car: &Powertrain,
    cycle: &Cycle,
    spec: &Spec,
    model: &str,
) -> Result<Run, OptimizeError> {
    optimize_with_progress(car, cycle, spec, model, None)
}

/// As [`optimize_named`], reporting the solver's progress (steps done) to `progress`.
pub fn optimize_with_progress(
    car: &Powertrain,
    cycle: &Cycle,
    spec: &Spec,
    model: &str,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<Run, OptimizeError> {
    let t0 = Instant::now();
    let problem = build(car, cycle, spec)?;
    let cost_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let solved = match progress {
        Some(f) => dp::solve_with_progress(&problem.grid, &problem.cost, f),
        None => dp::solve(&problem.grid, &problem.cost),
    };
    let solution = solved.map_err(|source| OptimizeError::Solver {
        cycle: problem.cycle.name.clone(),
        source,
    })?;
    let solve_seconds = t1.elapsed().as_secs_f64();
    let points = reconstruct(car, &problem, &solution, spec)?;
    Ok(finish(
        car,
        problem,
        solution,
        points,
        model,
        (cost_seconds, solve_seconds),
    ))
}

/// The summary of a solved problem and its reconstructed points.
pub(crate) fn finish(
    car: &Powertrain,
    problem: EmsProblem,
    solution: dp::Solution,
    points: Vec<OperatingPoint>,
    model: &str,
    (cost_seconds, solve_seconds): (f64, f64),
) -> Run {
    let soc: Vec<f64> = solution
        .states
        .iter()
        .map(|x| (problem.energy_min_j + *x as f64 * problem.grid_j) / problem.energy_capacity_j)
        .collect();
    let detail = summarize(car, &problem.cycle, &points);
    let (mut eb, mut nb, mut em, mut nm) = (0.0, 0, 0.0, 0);
    for p in &points {
        if p.battery_internal_w.abs() > 1.0 {
            let e = if p.battery_internal_w > 0.0 {
                p.battery_internal_w / p.battery_terminal_w
            } else {
                p.battery_terminal_w / p.battery_internal_w
            };
            eb += e;
            nb += 1;
        }
        for m in p.machines.as_slice() {
            if m.mech_w.abs() > drivetrain::MODE_ZERO_W {
                em += m.efficiency;
                nm += 1;
            }
        }
    }
    let result = DpResult {
        vehicle: car.name().to_string(),
        cycle: problem.cycle.name.clone(),
        model: model.to_string(),
        fuel_g: solution.total_cost,
        fuel_l_per_100km: detail.fuel_l_per_100km
            * if detail.fuel_g > 0.0 {
                solution.total_cost / detail.fuel_g
            } else {
                1.0
            },
        distance_km: detail.distance_km,
        soc_start: soc[0],
        soc_end: soc[soc.len() - 1],
        soc_min_reached: soc.iter().copied().fold(f64::INFINITY, f64::min),
        soc_max_reached: soc.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        cost_seconds,
        solve_seconds,
        grid: GridInfo {
            n_x: problem.grid.n_states,
            n_u: problem.controls_w.len(),
            n_t: problem.cycle.n_steps(),
            step_j: problem.grid_j,
        },
        detail,
        mean_battery_efficiency: if nb > 0 { eb / f64::from(nb) } else { 1.0 },
        mean_motor_efficiency: if nm > 0 { em / f64::from(nm) } else { 1.0 },
        unmet_steps: problem.unmet.iter().map(|(k, _)| *k).collect(),
        unmet_energy_j: problem.unmet.iter().map(|(_, w)| w).sum(),
    };
    Run {
        problem,
        solution,
        points,
        soc,
        result,
    }
}

/// [`optimize_named`] labelled "custom".
pub fn optimize(car: &Powertrain, cycle: &Cycle, spec: &Spec) -> Result<Run, OptimizeError> {
    optimize_named(car, cycle, spec, "custom")
}
