//! Fair comparison with the DP when a forward run does not end at its starting SOC: the DP
//! optimum re-solved to end where the run ended, and the DP's marginal price of stored energy.

use crate::error::RulesError;

/// The DP's minimal fuel (g) on `run`'s cycle when the battery must end at `soc_end`
/// (rounded to the energy grid) instead of at its start: the benchmark a run that ends
/// at `soc_end` should be measured against, with no price of energy needed.
///
/// Reuses the run's cost matrix; one solve (about 0.3 s on the NEDC in release).
pub fn dp_fuel_at_end_soc(run: &problem::Run, soc_end: f64) -> Result<f64, RulesError> {
    let p = &run.problem;
    let cell = ((soc_end * p.energy_capacity_j - p.energy_min_j) / p.grid_j).round();
    if !(cell.is_finite() && cell >= 0.0 && cell < p.grid.n_states as f64) {
        return Err(RulesError::Setting {
            field: "soc_end",
            rule: "must lie in the battery's SOC window",
            value: soc_end,
        });
    }
    let mut grid = p.grid.clone();
    grid.end = dp::End::Exact(cell as usize);
    dp::solve(&grid, &p.cost)
        .map(|s| s.total_cost)
        .map_err(|e| RulesError::Optimize(format!("{}: {e}", p.cycle.name)))
}

/// The DP's marginal price of stored battery energy on `run`'s cycle (g/J): the fuel saved
/// per joule more at the end, by central difference over ±`delta_soc` around the start SOC.
/// It is what a run's surplus or deficit is worth to the optimum (the equivalence factor
/// of ECMS), usually below the price of charging at standstill (fig. 6.4).
pub fn dp_energy_price(run: &problem::Run, delta_soc: f64) -> Result<f64, RulesError> {
    let s0 = run.soc.first().copied().unwrap_or(0.5);
    let lo = dp_fuel_at_end_soc(run, s0 - delta_soc)?;
    let hi = dp_fuel_at_end_soc(run, s0 + delta_soc)?;
    Ok((hi - lo) / (2.0 * delta_soc * run.problem.energy_capacity_j))
}

/// The DP's minimal fuel for every end SOC of the window at once ([`dp::end_costs`]: one
/// forward pass on `run`'s cost matrix), so many runs can each be measured against the DP
/// that ends where they did without a solve each.
#[derive(Debug, Clone)]
pub struct DpEndFuel {
    costs: dp::EndCosts,
    energy_capacity_j: f64,
    energy_min_j: f64,
    grid_j: f64,
    n_states: usize,
    soc_start: f64,
}

/// [`DpEndFuel`] for `run`'s problem.
pub fn dp_fuel_by_end_soc(run: &problem::Run) -> Result<DpEndFuel, RulesError> {
    let p = &run.problem;
    let mut grid = p.grid.clone();
    grid.end = dp::End::Window(0, p.grid.n_states - 1);
    let costs = dp::end_costs(&grid, &p.cost)
        .map_err(|e| RulesError::Optimize(format!("{}: {e}", p.cycle.name)))?;
    Ok(DpEndFuel {
        costs,
        energy_capacity_j: p.energy_capacity_j,
        energy_min_j: p.energy_min_j,
        grid_j: p.grid_j,
        n_states: p.grid.n_states,
        soc_start: run.soc.first().copied().unwrap_or(0.5),
    })
}

impl DpEndFuel {
    /// The DP's minimal fuel (g) ending at `soc_end` (rounded to the grid), as
    /// [`dp_fuel_at_end_soc`] gives it.
    pub fn at(&self, soc_end: f64) -> Result<f64, RulesError> {
        let cell = ((soc_end * self.energy_capacity_j - self.energy_min_j) / self.grid_j).round();
        let bad = || RulesError::Setting {
            field: "soc_end",
            rule: "must lie in the battery's SOC window and be reachable on the cycle",
            value: soc_end,
        };
        if !(cell.is_finite() && cell >= 0.0 && cell < self.n_states as f64) {
            return Err(bad());
        }
        let c = self.costs.at(cell as usize);
        if c.is_finite() {
            Ok(c)
        } else {
            Err(bad())
        }
    }

    /// The DP's marginal price of stored energy (g/J) by central difference over
    /// ±`delta_soc` around the start SOC, as [`dp_energy_price`] gives it.
    pub fn price(&self, delta_soc: f64) -> Result<f64, RulesError> {
        let lo = self.at(self.soc_start - delta_soc)?;
        let hi = self.at(self.soc_start + delta_soc)?;
        Ok((hi - lo) / (2.0 * delta_soc * self.energy_capacity_j))
    }
}
