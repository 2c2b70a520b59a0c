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
