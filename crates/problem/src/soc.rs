//! Beyond the thesis: the battery as SOC-dependent inside the DP (the thesis evaluated it at
//! SOC 0.5 throughout, §2.4.3). Costs are computed at a few SOC nodes and interpolated
//! linearly per state, and the solver's vectorised segmented path solves it (bit-identical to its scalar
//! state-dependent path).

use crate::build::{build, cost_rows, EmsProblem, ProblemError, Spec};
use crate::optimize::{finish, point_on_path, OptimizeError, Run};
use cycles::Cycle;
use drivetrain::Powertrain;
use std::time::Instant;

/// Costs at SOC nodes, interpolated linearly in SOC for each state (+∞ where either
/// neighbouring node is infeasible), held as the solver's segmented cost: per segment
/// between two nodes `c0 + f(x) · (c1 − c0)`, the same float operations as `interp::lerp`.
#[derive(Debug, Clone)]
pub struct SocDependentCost {
    cost: dp::SegmentedCost,
    energy_min_j: f64,
    grid_j: f64,
    energy_capacity_j: f64,
}

impl SocDependentCost {
    fn soc(&self, x: usize) -> f64 {
        (self.energy_min_j + x as f64 * self.grid_j) / self.energy_capacity_j
    }

    /// From one cost table per SOC node (`tables[i][k * n_u + j]`) for the problem's states.
    fn new(p: &EmsProblem, nodes_soc: &[f64], tables: &[Vec<f64>]) -> Result<Self, ProblemError> {
        let (n_x, n_t, n_u) = (p.grid.n_states, p.cycle.n_steps(), p.controls_w.len());
        let soc = |x: usize| (p.energy_min_j + x as f64 * p.grid_j) / p.energy_capacity_j;
        let mut seg_of = Vec::with_capacity(n_x);
        let mut weight = Vec::with_capacity(n_x);
        for x in 0..n_x {
            let (i, f) = interp::segment(nodes_soc, soc(x));
            seg_of.push(i);
            weight.push(f.clamp(0.0, 1.0));
        }
        // The node segments the states fall in, in order, and where each starts.
        let mut segs: Vec<usize> = Vec::new();
        let mut starts = Vec::new();
        for (x, &i) in seg_of.iter().enumerate() {
            if segs.last() != Some(&i) {
                segs.push(i);
                starts.push(x);
            }
        }
        starts.push(n_x);
        let n_seg = segs.len();
        let mut a = Vec::with_capacity(n_t * n_seg * n_u);
        let mut b = Vec::with_capacity(n_t * n_seg * n_u);
        for k in 0..n_t {
            for &i in &segs {
                for j in 0..n_u {
                    let (c0, c1) = (tables[i][k * n_u + j], tables[i + 1][k * n_u + j]);
                    let inf = c0.is_infinite() || c1.is_infinite();
                    a.push(if inf { f64::INFINITY } else { c0 });
                    b.push(if inf { 0.0 } else { c1 - c0 });
                }
            }
        }
        Ok(SocDependentCost {
            cost: dp::SegmentedCost::new(n_t, n_u, starts, weight, a, b)
                .map_err(|e| ProblemError::Cycle(e.to_string()))?,
            energy_min_j: p.energy_min_j,
            grid_j: p.grid_j,
            energy_capacity_j: p.energy_capacity_j,
        })
    }
}

impl dp::StateCost for SocDependentCost {
    fn n_steps(&self) -> usize {
        self.cost.n_steps()
    }

    fn cost(&self, k: usize, x: usize, j: usize) -> f64 {
        self.cost.cost(k, x, j)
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
    crate::size::refuse_too_big(crate::size::soc_dependent_size(car, cycle, spec, n_nodes)?)?;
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
    let cost = SocDependentCost::new(&problem, &nodes_soc, &tables)?;
    let cost_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut solution =
        dp::solve_segmented(&problem.grid, &cost.cost).map_err(|source| OptimizeError::Solver {
            cycle: problem.cycle.name.clone(),
            source,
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
