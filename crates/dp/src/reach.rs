//! The optimal cost of ending at each state of the end window, from one forward pass: what
//! [`solve`](crate::solve) with `End::Exact(x)` gives for every `x` at once.

use crate::cost::CostMatrix;
use crate::error::{invalid, DpError};
use crate::grid::{target_windows, Grid, Span};
use crate::kernel::{Kernel, MatrixStepper, Stepper};
use crate::layer::Layer;

/// The minimal cost of reaching each end state: `costs[i]` for state `lo + i`, `+∞` for a
/// state of the window that no path reaches.
#[derive(Debug, Clone, PartialEq)]
pub struct EndCosts {
    /// The first state of `costs`.
    pub lo: usize,
    /// Minimal total cost per end state.
    pub costs: Vec<f64>,
}

impl EndCosts {
    /// The minimal cost of ending at state `x` (`+∞` if no path ends there).
    pub fn at(&self, x: usize) -> f64 {
        x.checked_sub(self.lo)
            .and_then(|i| self.costs.get(i))
            .copied()
            .unwrap_or(f64::INFINITY)
    }
}

/// The minimal cost of ending at every state of the grid's end window, bit-identical to
/// `solve` with `End::Exact(x)` for each `x` (the same cost-to-come, added in the same
/// order), for the price of one forward pass without backtracking.
///
/// # Errors
/// As [`solve`](crate::solve): [`DpError::InvalidGrid`] for a malformed grid or cost width,
/// [`DpError::Infeasible`] when no end state is reachable.
pub fn end_costs(grid: &Grid, cost: &CostMatrix) -> Result<EndCosts, DpError> {
    end_costs_with(grid, cost, Kernel::configured())
}

fn end_costs_with(grid: &Grid, cost: &CostMatrix, kernel: Kernel) -> Result<EndCosts, DpError> {
    let n_steps = cost.n_steps();
    grid.validate(n_steps)?;
    if cost.n_controls() != grid.n_controls() {
        return Err(invalid(format!(
            "cost matrix has {} controls, u_steps has {}",
            cost.n_controls(),
            grid.n_controls()
        )));
    }
    let st = MatrixStepper {
        u: &grid.u_steps,
        cost,
        kernel,
    };
    rayon::scope(|_| forward(grid, n_steps, &st))
}

fn forward(grid: &Grid, n_steps: usize, st: &MatrixStepper<'_>) -> Result<EndCosts, DpError> {
    let (n, u) = (grid.n_states, st.u_steps());
    let infeasible = |from_step| DpError::Infeasible { from_step, n_steps };
    let targets = target_windows(grid, n_steps);
    if !targets[0].is_some_and(|h| h.contains(grid.x0)) {
        return Err(infeasible(0));
    }
    let margin = (u[u.len() - 1] - u[0]) as usize;
    let mut layer = Layer::new(margin);
    layer.reset(Span::new(grid.x0, grid.x0), 0)[0] = 0.0;
    let mut next = Layer::new(margin);
    let mut ctl = Vec::new();
    for k in 0..n_steps {
        st.controls(k, &mut ctl);
        let dst = ctl
            .first()
            .zip(ctl.last())
            .and_then(|(&a, &b)| layer.span().widen(u[a], u[b], n))
            .and_then(|s| s.intersect(targets[k + 1]?))
            .ok_or_else(|| infeasible(k + 1))?;
        st.relax(k, &ctl, &layer, dst, &mut next)?;
        if !next.trim() {
            return Err(infeasible(k + 1));
        }
        std::mem::swap(&mut layer, &mut next);
    }
    Ok(EndCosts {
        lo: layer.lo,
        costs: layer.vals().to_vec(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench_support::SplitMix64;
    use crate::grid::End;

    #[test]
    fn every_end_state_costs_what_an_exact_end_solve_gives() {
        for seed in 0..300u64 {
            let mut r = SplitMix64::new(seed);
            let n = r.range(1, 30);
            let u_max = r.range(0, 3.min(n - 1)) as i64;
            let u_steps: Vec<i64> = (-u_max..=u_max).collect();
            let n_steps = r.range(0, 20);
            let x0 = r.range(0, n - 1);
            let m = u_steps.len();
            let cost = CostMatrix::from_fn(n_steps, m, |_, _| {
                if r.next_f64() < 0.2 {
                    f64::INFINITY
                } else {
                    r.next_f64()
                }
            })
            .unwrap();
            let grid = Grid::new(n, x0, End::Window(0, n - 1), u_steps);
            let all = end_costs(&grid, &cost);
            let convex = end_costs_with(&grid, &cost, Kernel::Convex { min_run: 1 });
            assert_eq!(all, convex, "seed {seed}");
            for x in 0..n {
                let exact = Grid {
                    end: End::Exact(x),
                    ..grid.clone()
                };
                let want = crate::solve(&exact, &cost).map(|s| s.total_cost);
                match (&all, want) {
                    (Ok(a), Ok(w)) => assert_eq!(a.at(x), w, "seed {seed}, x {x}"),
                    (Ok(a), Err(_)) => assert_eq!(a.at(x), f64::INFINITY, "seed {seed}, x {x}"),
                    (Err(_), Ok(w)) => panic!("seed {seed}: end_costs failed, x {x} costs {w}"),
                    (Err(_), Err(_)) => {}
                }
            }
        }
    }
}
