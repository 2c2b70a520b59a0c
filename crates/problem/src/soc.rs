//! Beyond the thesis: the battery as SOC-dependent inside the DP (the thesis evaluated it at
//! SOC 0.5 throughout, §2.4.3). Costs are computed at a few SOC nodes and interpolated
//! linearly per state, and the generic solver's state-dependent path solves it.

use crate::build::{build, cost_rows, EmsProblem, ProblemError, Spec};
use crate::optimize::{finish, point_on_path, OptimizeError, Run};
use cycles::Cycle;
use drivetrain::Powertrain;
use std::time::Instant;

/// Costs at SOC nodes, interpolated linearly in SOC for each state; +∞ where either
/// neighbouring node is infeasible.
#[derive(Debug, Clone)]
pub struct SocDependentCost {
    n_steps: usize,
    n_controls: usize,
    nodes_soc: Vec<f64>,
    tables: Vec<Vec<f64>>,
    energy_min_j: f64,
    grid_j: f64,
    energy_capacity_j: f64,
}

impl SocDependentCost {
    fn soc(&self, x: usize) -> f64 {
        (self.energy_min_j + x as f64 * self.grid_j) / self.energy_capacity_j
    }
}

impl dp::StateCost for SocDependentCost {
    fn n_steps(&self) -> usize {
        self.n_steps
    }

    fn cost(&self, k: usize, x: usize, j: usize) -> f64 {
        let (i, f) = interp::segment(&self.nodes_soc, self.soc(x));
        let at = k * self.n_controls + j;
        let (c0, c1) = (self.tables[i][at], self.tables[i + 1][at]);
        if c0.is_infinite() || c1.is_infinite() {
            return f64::INFINITY;
        }
        interp::lerp(c0, c1, f.clamp(0.0, 1.0))
    }
}

/// The DP optimum with the battery's V_oc(SOC) and R(SOC) at the state's own SOC, costs
/// tabulated at `n_nodes` SOCs across the window. The reported fuel is that of the
/// reconstructed path evaluated at each step's exact SOC.
pub fn optimize_soc_dependent(
    car: &Powertrain,
    cycle: &Cycle,
    spec: &Spec,
    n_nodes: usize,
    model: &str,
) -> Result<Run, OptimizeError> {
    if !(2..=50).contains(&n_nodes) {
        return Err(ProblemError::Setting {
            field: "n_nodes",
            rule: "must be in [2, 50]",
            value: n_nodes as f64,
        }
        .into());
    }
    let t0 = Instant::now();
    let problem: EmsProblem = build(car, cycle, spec)?;
    let batt = car
        .battery()
        .ok_or_else(|| ProblemError::NotHybrid(car.name().to_string()))?;
    let layout = car.layout(&spec.toggles, spec.gear);
    let nodes_soc: Vec<f64> = (0..n_nodes)
        .map(|i| batt.soc_min + (batt.soc_max - batt.soc_min) * i as f64 / (n_nodes - 1) as f64)
        .collect();
    let n_t = problem.cycle.n_steps();
    let n_u = problem.controls_w.len();
    let mut tables = Vec::with_capacity(n_nodes);
    for soc in &nodes_soc {
        let rows = cost_rows(
            layout.as_ref(),
            &problem.cycle,
            &problem.controls_w,
            &problem.grid.u_steps,
            spec,
            *soc,
        );
        let rows: Vec<Vec<f64>> = rows
            .into_iter()
            .map(|r| r.map_or_else(|_| vec![f64::INFINITY; n_u], |(c, _, _)| c))
            .collect();
        tables.push(rows.concat());
    }
    let cost = SocDependentCost {
        n_steps: n_t,
        n_controls: n_u,
        nodes_soc,
        tables,
        energy_min_j: problem.energy_min_j,
        grid_j: problem.grid_j,
        energy_capacity_j: problem.energy_capacity_j,
    };
    let cost_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut solution = dp::solve_state_dependent(&problem.grid, &cost).map_err(|source| {
        OptimizeError::Solver {
            cycle: problem.cycle.name.clone(),
            source,
        }
    })?;
    let solve_seconds = t1.elapsed().as_secs_f64();
    let points: Vec<_> = (0..n_t)
        .map(|k| {
            let soc = cost.soc(solution.states[k]);
            let p_s = problem.controls_w[solution.controls[k]];
            point_on_path(layout.as_ref(), &problem.cycle, k, p_s, spec, soc)
        })
        .collect::<Result<_, _>>()?;
    // Report the path's fuel at its exact SOCs rather than the interpolated total.
    solution.total_cost = points.iter().map(|p| p.fuel_g_s).sum();
    Ok(finish(
        car,
        problem,
        solution,
        points,
        model,
        (cost_seconds, solve_seconds),
    ))
}
