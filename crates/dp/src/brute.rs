//! Exhaustive enumeration of all control sequences: a test oracle for tiny problems.

use std::collections::BTreeSet;

use crate::cost::{CostMatrix, StateCost};
use crate::error::{invalid, DpError};
use crate::grid::Grid;
use crate::solver::Solution;

/// Largest number of control sequences (`n_controls ^ n_steps`) the brute force accepts.
pub const BRUTE_FORCE_LIMIT: f64 = 1e7;

/// Solves the problem of [`solve`](crate::solve) by trying every control sequence.
///
/// A **test oracle** with none of the solver's machinery: depth-first enumeration in
/// lexicographic control order, costs summed in step order from 0 (so an optimal total is
/// bit-identical to the solver's), the first sequence of minimal cost kept. Its path may
/// differ from the solver's among equally cheap ones. On failure `from_step` is computed
/// straight from its definition in [`DpError::Infeasible`], with explicit state sets.
///
/// # Errors
/// As [`solve`](crate::solve); also [`DpError::InvalidGrid`] when
/// `n_controls ^ n_steps` exceeds [`BRUTE_FORCE_LIMIT`].
pub fn brute_force(grid: &Grid, cost: &CostMatrix) -> Result<Solution, DpError> {
    grid.validate(cost.n_steps())?;
    if cost.n_controls() != grid.n_controls() {
        return Err(invalid(
            "cost matrix has a different number of controls than u_steps",
        ));
    }
    brute_force_state_dependent(grid, cost)
}

/// [`brute_force`] for a state-dependent cost, the oracle of
/// [`solve_state_dependent`](crate::solve_state_dependent).
pub fn brute_force_state_dependent(
    grid: &Grid,
    cost: &impl StateCost,
) -> Result<Solution, DpError> {
    let n_steps = cost.n_steps();
    grid.validate(n_steps)?;
    if (grid.n_controls() as f64).powi(n_steps as i32) > BRUTE_FORCE_LIMIT {
        return Err(invalid("problem too large for brute force"));
    }
    let oracle = Oracle {
        grid,
        cost,
        n_steps,
    };
    let mut best = None;
    let mut path = Vec::with_capacity(n_steps);
    if oracle.allowed(0, grid.x0 as i64) {
        oracle.enumerate(grid.x0, 0.0, &mut path, &mut best)?;
    }
    match best {
        Some((total_cost, controls)) => {
            let mut states = vec![grid.x0];
            for (k, &j) in controls.iter().enumerate() {
                states.push((states[k] as i64 + grid.u_steps[j]) as usize);
            }
            Ok(Solution {
                total_cost,
                states,
                controls,
            })
        }
        None => Err(DpError::Infeasible {
            from_step: oracle.first_dead_step()?,
            n_steps,
        }),
    }
}

struct Oracle<'a, C> {
    grid: &'a Grid,
    cost: &'a C,
    n_steps: usize,
}

impl<C: StateCost> Oracle<'_, C> {
    fn allowed(&self, k: usize, x: i64) -> bool {
        let in_bounds = match &self.grid.bounds {
            Some(b) => b[k].0 as i64 <= x && x <= b[k].1 as i64,
            None => true,
        };
        0 <= x && x < self.grid.n_states as i64 && in_bounds
    }

    /// The finite cost of moving from `x` with control `j` at step `k` onto an allowed
    /// state, with that state.
    fn edge(&self, k: usize, x: usize, j: usize) -> Result<Option<(usize, f64)>, DpError> {
        let y = x as i64 + self.grid.u_steps[j];
        if !self.allowed(k + 1, y) {
            return Ok(None);
        }
        let c = self.cost.cost(k, x, j);
        if c.is_nan() || c < 0.0 {
            return Err(invalid(format!(
                "cost({k}, {x}, {j}) = {c} is NaN or negative"
            )));
        }
        Ok((c < f64::INFINITY).then_some((y as usize, c)))
    }

    fn enumerate(
        &self,
        x: usize,
        acc: f64,
        path: &mut Vec<usize>,
        best: &mut Option<(f64, Vec<usize>)>,
    ) -> Result<(), DpError> {
        let k = path.len();
        if k == self.n_steps {
            let (lo, hi) = self.grid.end.range();
            let better = match best {
                Some((b, _)) => acc < *b,
                None => true,
            };
            if lo <= x && x <= hi && acc < f64::INFINITY && better {
                *best = Some((acc, path.clone()));
            }
            return Ok(());
        }
        for j in 0..self.grid.n_controls() {
            if let Some((y, c)) = self.edge(k, x, j)? {
                path.push(j);
                self.enumerate(y, acc + c, path, best)?;
                path.pop();
            }
        }
        Ok(())
    }

    /// `from_step` by its definition: forward sets of the states reached at finite
    /// cost, target sets by moving back over every shift in `min(u)..=max(u)`.
    fn first_dead_step(&self) -> Result<usize, DpError> {
        let (g, n_steps) = (self.grid, self.n_steps);
        let (umin, umax) = (g.u_steps[0], g.u_steps[g.n_controls() - 1]);
        let (end_lo, end_hi) = g.end.range();
        let mut target: Vec<BTreeSet<i64>> = vec![BTreeSet::new(); n_steps + 1];
        target[n_steps] = (end_lo as i64..=end_hi as i64)
            .filter(|&x| self.allowed(n_steps, x))
            .collect();
        for k in (0..n_steps).rev() {
            target[k] = (0..g.n_states as i64)
                .filter(|&x| {
                    self.allowed(k, x) && (umin..=umax).any(|d| target[k + 1].contains(&(x + d)))
                })
                .collect();
        }
        let mut reached = BTreeSet::new();
        if self.allowed(0, g.x0 as i64) {
            reached.insert(g.x0 as i64);
        }
        for (k, target) in target.iter().enumerate() {
            if reached.intersection(target).next().is_none() {
                return Ok(k);
            }
            let mut next = BTreeSet::new();
            for &x in reached.iter().filter(|_| k < n_steps) {
                for j in 0..g.n_controls() {
                    if let Some((y, _)) = self.edge(k, x as usize, j)? {
                        next.insert(y as i64);
                    }
                }
            }
            reached = next;
        }
        // Only reached when every surviving path's sum overflows to +inf.
        Ok(n_steps)
    }
}
