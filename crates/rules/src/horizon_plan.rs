//! The windows of a receding-horizon DP over one cycle ([`crate::HorizonDp`]): each solved
//! from the battery's state on the DP's grid, the last ones to the start SOC, the tail
//! followed while the battery stays on it.

use crate::error::RulesError;
use crate::horizon::HorizonTrace;

/// The cost of the stored energy a window ends with: `linear · Δ + curvature · Δ²` (g) for
/// `Δ = E_target − E` (J), the energy short of the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Terminal {
    /// The SOC the window should end at.
    pub target_soc: f64,
    /// Price of the first joule short of it (g/J).
    pub linear_g_per_j: f64,
    /// How fast the price rises with the shortfall (g/J²).
    pub curvature_g_per_j2: f64,
}

/// The windows of one cycle: the DP's problem, where the last windows end, the tail
/// solved once the window reached the cycle's end, and what was applied.
#[derive(Debug, Clone)]
pub(crate) struct Planner {
    pub problem: problem::EmsProblem,
    /// Steps per window.
    horizon: usize,
    reuse_tail: bool,
    /// The grid state the runs start (and the last windows end) at.
    x_ref: usize,
    /// The solved tail: first step, states from it, controls from it.
    tail: Option<(usize, Vec<usize>, Vec<usize>)>,
    /// The control index applied at each step so far.
    applied: Vec<usize>,
    /// Windows solved.
    solves: usize,
}

impl Planner {
    pub fn new(problem: problem::EmsProblem, horizon: usize, reuse_tail: bool) -> Self {
        Self {
            x_ref: problem.grid.x0,
            problem,
            horizon,
            reuse_tail,
            tail: None,
            applied: Vec::new(),
            solves: 0,
        }
    }

    /// Steps per window.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// The SOC of grid state `x`.
    pub fn soc(&self, x: usize) -> f64 {
        let p = &self.problem;
        (p.energy_min_j + x as f64 * p.grid_j) / p.energy_capacity_j
    }

    /// The grid state nearest to `soc`.
    pub fn state(&self, soc: f64) -> usize {
        let p = &self.problem;
        let x = ((soc * p.energy_capacity_j - p.energy_min_j) / p.grid_j).round();
        (x.max(0.0) as usize).min(p.grid.n_states - 1)
    }

    /// The control index for step `k` from state `x` (recorded as applied): the tail
    /// followed, or a window solved, its end costed by `terminal` where it does not reach
    /// the start SOC.
    pub fn control(&mut self, k: usize, x: usize, terminal: Terminal) -> Result<usize, RulesError> {
        let n = self.problem.cycle.n_steps();
        let end = (k + self.horizon).min(n);
        let followed = self
            .tail
            .as_ref()
            .filter(|_| end == n && self.reuse_tail)
            .and_then(|(k0, states, controls)| {
                (states.get(k - k0) == Some(&x)).then(|| controls[k - k0])
            });
        let j = match followed {
            Some(j) => j,
            None => self.solve(k, end, x, terminal)?,
        };
        self.applied.push(j);
        Ok(j)
    }

    /// Solves the window `k..end` from `x` and returns its first control. A window that
    /// reaches the cycle's end ends at the start SOC where that is reachable. The others:
    /// one forward pass gives the least fuel to every end state ([`dp::end_costs`]), the end
    /// state with the least fuel plus terminal cost is chosen, and the window solved to it.
    /// Where no path of a window stays feasible (the battery at an end of its window before
    /// a step that needs it), shorter windows are tried.
    fn solve(
        &mut self,
        k: usize,
        end: usize,
        x: usize,
        terminal: Terminal,
    ) -> Result<usize, RulesError> {
        let n = self.problem.cycle.n_steps();
        if end == n {
            // Where the start SOC is out of reach from here, the end is costed instead.
            if let Some(first) = self.solve_to(k, end, x, self.x_ref)? {
                return Ok(first);
            }
        }
        let mut len = end - k;
        loop {
            let (grid, cost) = self.window(k, k + len, x, dp::End::Window(0, usize::MAX))?;
            self.solves += 1;
            match dp::end_costs(&grid, &cost) {
                Ok(ends) => {
                    let best = self.best_end(&ends, terminal);
                    if let Some(first) = self.solve_to(k, k + len, x, best)? {
                        return Ok(first);
                    }
                }
                Err(dp::DpError::Infeasible { .. }) => {}
                Err(e) => return Err(RulesError::Optimize(e.to_string())),
            }
            if len == 1 {
                return Err(RulesError::Optimize(format!(
                    "{}: t = {k} s: no feasible control from SOC {:.4} on the {} J grid",
                    self.problem.cycle.name,
                    self.soc(x),
                    self.problem.grid_j
                )));
            }
            len /= 2;
        }
    }

    /// The window `k..end` solved from `x` to `to`: its first control (the tail kept where
    /// the window reaches the cycle's end), `None` where `to` is out of reach.
    fn solve_to(
        &mut self,
        k: usize,
        end: usize,
        x: usize,
        to: usize,
    ) -> Result<Option<usize>, RulesError> {
        let (grid, cost) = self.window(k, end, x, dp::End::Exact(to))?;
        self.solves += 1;
        match dp::solve(&grid, &cost) {
            Ok(sol) => {
                let first = sol.controls[0];
                if end == self.problem.cycle.n_steps() {
                    self.tail = Some((k, sol.states, sol.controls));
                }
                Ok(Some(first))
            }
            Err(dp::DpError::Infeasible { .. }) => Ok(None),
            Err(e) => Err(RulesError::Optimize(e.to_string())),
        }
    }

    /// The end state with the least fuel to it plus terminal cost (the lowest on a tie).
    fn best_end(&self, ends: &dp::EndCosts, t: Terminal) -> usize {
        let p = &self.problem;
        let target_j = t.target_soc * p.energy_capacity_j - p.energy_min_j;
        let cost = |i: usize, fuel: f64| {
            let short_j = target_j - (ends.lo + i) as f64 * p.grid_j;
            fuel + t.linear_g_per_j * short_j + t.curvature_g_per_j2 * short_j * short_j
        };
        ends.costs
            .iter()
            .enumerate()
            .filter(|(_, c)| c.is_finite())
            .map(|(i, c)| (i, cost(i, *c)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(ends.lo, |(i, _)| ends.lo + i)
    }

    /// The window `k..end` from state `x` with the DP's costs, ending as `end_state` says
    /// (a window's upper end past the grid is the grid's top state).
    fn window(
        &self,
        k: usize,
        end: usize,
        x: usize,
        end_state: dp::End,
    ) -> Result<(dp::Grid, dp::CostMatrix), RulesError> {
        let p = &self.problem;
        let n_u = p.controls_w.len();
        let rows = p.cost.as_slice()[k * n_u..end * n_u].to_vec();
        let cost = dp::CostMatrix::new(end - k, n_u, rows)
            .map_err(|e| RulesError::Optimize(e.to_string()))?;
        let top = p.grid.n_states - 1;
        let end_state = match end_state {
            dp::End::Window(lo, hi) => dp::End::Window(lo, hi.min(top)),
            exact @ dp::End::Exact(_) => exact,
        };
        let grid = dp::Grid::new(p.grid.n_states, x, end_state, p.grid.u_steps.clone());
        Ok((grid, cost))
    }

    /// What was applied, on the DP's grid.
    pub fn trace(&self) -> HorizonTrace {
        let p = &self.problem;
        let planned_fuel_g = self
            .applied
            .iter()
            .enumerate()
            .fold(0.0, |sum, (k, j)| sum + p.cost.get(k, *j));
        HorizonTrace {
            controls: self.applied.clone(),
            controls_w: self.applied.iter().map(|j| p.controls_w[*j]).collect(),
            planned_fuel_g,
            solves: self.solves,
        }
    }
}
