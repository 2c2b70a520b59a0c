//! Exhaustive enumeration of every (mode, control) sequence: the test oracle of the
//! multi-mode solver.

use std::collections::BTreeSet;

use crate::brute::BRUTE_FORCE_LIMIT;
use crate::error::{invalid, DpError};
use crate::grid::Grid;
use crate::modes::{ModeCost, ModeGraph, ModeSolution};

/// Solves the problem of [`solve_modes`](crate::solve_modes) by trying every sequence of
/// start mode, transitions and controls.
///
/// Depth-first in lexicographic order (start mode, then per step the mode of the step,
/// then the control), costs summed as `(acc + transition) + move` from 0 so an optimal
/// total is bit-identical to the solver's; the first sequence of minimal cost is kept, so
/// its path may differ from the solver's among equally cheap ones. `from_step` on failure
/// comes straight from its definition, with explicit sets of (mode, state) pairs.
///
/// # Errors
/// As [`solve_modes`](crate::solve_modes); also [`DpError::InvalidGrid`] when
/// `(n_modes · n_controls) ^ n_steps` exceeds [`BRUTE_FORCE_LIMIT`].
pub fn brute_force_modes(
    grid: &Grid,
    modes: &ModeGraph,
    cost: &ModeCost,
) -> Result<ModeSolution, DpError> {
    let n_steps = cost.n_steps();
    grid.validate(n_steps)?;
    modes.validate(cost.n_classes())?;
    if cost.n_controls() != grid.n_controls() {
        return Err(invalid(
            "mode cost has a different number of controls than u_steps",
        ));
    }
    let width = (modes.n_modes() * grid.n_controls()) as f64;
    if width.powi(n_steps as i32) > BRUTE_FORCE_LIMIT {
        return Err(invalid("problem too large for brute force"));
    }
    let o = Oracle { grid, modes, cost };
    let mut best: Option<(f64, Path, usize)> = None;
    if o.allowed(0, grid.x0 as i64) {
        for &m in &modes.start {
            let mut path = Vec::new();
            let mut found = None;
            o.enumerate(m, grid.x0, 0.0, &mut path, &mut found);
            if let Some((c, p)) = found {
                if best.as_ref().is_none_or(|b| c < b.0) {
                    best = Some((c, p, m));
                }
            }
        }
    }
    let Some((total_cost, path, m0)) = best else {
        return Err(DpError::Infeasible {
            from_step: o.first_dead_step(),
            n_steps,
        });
    };
    let mut states = vec![grid.x0];
    let mut mode_path = vec![m0];
    for (k, &(m, j)) in path.iter().enumerate() {
        states.push((states[k] as i64 + grid.u_steps[j]) as usize);
        mode_path.push(m);
    }
    Ok(ModeSolution {
        total_cost,
        states,
        modes: mode_path,
        controls: path.iter().map(|p| p.1).collect(),
    })
}

/// A path as (mode of the step, control) per step.
type Path = Vec<(usize, usize)>;

struct Oracle<'a> {
    grid: &'a Grid,
    modes: &'a ModeGraph,
    cost: &'a ModeCost,
}

impl Oracle<'_> {
    fn allowed(&self, k: usize, x: i64) -> bool {
        let in_bounds = match &self.grid.bounds {
            Some(b) => b[k].0 as i64 <= x && x <= b[k].1 as i64,
            None => true,
        };
        0 <= x && x < self.grid.n_states as i64 && in_bounds
    }

    /// Every finite step from `(m, x)` at step `k`: `(mode, control, state, transition
    /// cost, move cost)`, modes then controls ascending.
    fn edges(&self, k: usize, m: usize, x: usize) -> Vec<(usize, usize, usize, f64, f64)> {
        let mut out = Vec::new();
        let mut trans: Vec<_> = self
            .modes
            .transitions
            .iter()
            .filter(|t| t.from == m)
            .collect();
        trans.sort_by_key(|t| t.to);
        for t in trans {
            for j in 0..self.grid.n_controls() {
                let y = x as i64 + self.grid.u_steps[j];
                let c = self.cost.get(k, self.modes.class[t.to], j);
                if self.allowed(k + 1, y) && c < f64::INFINITY {
                    out.push((t.to, j, y as usize, t.cost, c));
                }
            }
        }
        out
    }

    fn enumerate(
        &self,
        m: usize,
        x: usize,
        acc: f64,
        path: &mut Path,
        best: &mut Option<(f64, Path)>,
    ) {
        let k = path.len();
        if k == self.cost.n_steps() {
            let (lo, hi) = self.grid.end.range();
            let better = best.as_ref().is_none_or(|b| acc < b.0);
            if lo <= x && x <= hi && acc < f64::INFINITY && better {
                *best = Some((acc, path.clone()));
            }
            return;
        }
        for (m2, j, y, t, c) in self.edges(k, m, x) {
            path.push((m2, j));
            self.enumerate(m2, y, (acc + t) + c, path, best);
            path.pop();
        }
    }

    /// `from_step` by its definition (see [`DpError::Infeasible`]).
    fn first_dead_step(&self) -> usize {
        let (g, n_steps) = (self.grid, self.cost.n_steps());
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
        let mut reached: BTreeSet<(usize, usize)> = BTreeSet::new();
        if self.allowed(0, g.x0 as i64) {
            reached.extend(self.modes.start.iter().map(|&m| (m, g.x0)));
        }
        for (k, target) in target.iter().enumerate() {
            if !reached.iter().any(|(_, x)| target.contains(&(*x as i64))) {
                return k;
            }
            if k == n_steps {
                break;
            }
            reached = reached
                .iter()
                .flat_map(|&(m, x)| self.edges(k, m, x))
                .map(|(m2, _, y, _, _)| (m2, y))
                .collect();
        }
        n_steps
    }
}
