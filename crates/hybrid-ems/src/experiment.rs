//! The finer steps a study composes beyond the commands: forward runs under any toggles, many
//! controllers on one prepared cycle, the DP's costate and its fuel against the end SOC.

use crate::{
    Controller, DpEndFuel, DpRun, OperatingPoint, PmpRun, Result, RuleRun, SimOptions, SimResult,
    Toggles, Trace, Vehicle,
};

/// The car driven over `trace` as a conventional one under the toggles `t` (the CLI's
/// `simulate` without controller is `t = Toggles::CONVENTIONAL`): the totals and the
/// operating point of every step.
pub fn simulate_conventional(
    vehicle: &Vehicle,
    trace: &Trace,
    t: &Toggles,
) -> Result<(SimResult, Vec<OperatingPoint>)> {
    Ok(drivetrain::simulate_conventional(
        vehicle.powertrain(),
        trace,
        t,
    )?)
}

/// A forward run of a fresh copy of `controller` (its state starts anew) over `trace` under
/// the toggles `t`.
pub fn simulate_rules(
    vehicle: &Vehicle,
    trace: &Trace,
    controller: &Controller,
    t: &Toggles,
    opts: &SimOptions,
) -> Result<RuleRun> {
    let mut c = controller.0.clone_box();
    Ok(rules::simulate(
        vehicle.powertrain(),
        trace,
        c.as_mut(),
        t,
        opts,
    )?)
}

/// A cycle made ready for many forward runs of one vehicle under one model: gears filled,
/// repeats laid out, every step's model and the charging price computed once.
#[derive(Debug)]
pub struct PreparedRuns<'a> {
    prep: rules::Prepared<'a>,
}

impl PreparedRuns<'_> {
    /// A forward run of `controller` (its state reset first).
    pub fn run(&self, controller: &mut Controller) -> Result<RuleRun> {
        Ok(self.prep.run(controller.0.as_mut())?)
    }

    /// PMP's shooting on the costate over `[0, s_max]` (g/J) to end within `soc_tol` of
    /// the start SOC, and the run at the costate found.
    pub fn pmp(&self, s_max_g_per_j: f64, soc_tol: f64) -> Result<PmpRun> {
        Ok(rules::pmp(&self.prep, s_max_g_per_j, soc_tol)?)
    }

    /// The cycle as prepared.
    pub fn trace(&self) -> &Trace {
        self.prep.cycle()
    }
}

/// Prepares `trace` for forward runs of `vehicle` under `t` (in the cycle's gears) and hands
/// the prepared runs to `work`.
pub fn with_prepared<R>(
    vehicle: &Vehicle,
    trace: &Trace,
    t: &Toggles,
    opts: &SimOptions,
    work: impl FnOnce(&PreparedRuns<'_>) -> Result<R>,
) -> Result<R> {
    let car = vehicle.powertrain();
    let layout = car.layout(t, drivetrain::GearMode::Cycle);
    let prep = rules::Prepared::new(car, layout.as_ref(), trace, opts)?;
    // Bound to a local so the runs drop before the layout they borrow.
    let runs = PreparedRuns { prep };
    work(&runs)
}

/// The DP costate on `dp`: the marginal price of stored energy (g/J), a central difference
/// over ±[`COSTATE_DELTA_SOC`](crate::COSTATE_DELTA_SOC) of end SOC; ECMS's factor.
pub fn equivalence_from_dp(dp: &DpRun) -> Result<f64> {
    Ok(rules::equivalence_from_dp(&dp.0)?)
}

/// The DP's optimal fuel as a function of the end SOC (from its last value function), to
/// compare a controller's run with the DP optimum ending where it ends.
pub fn dp_fuel_by_end_soc(dp: &DpRun) -> Result<DpEndFuel> {
    Ok(rules::dp_fuel_by_end_soc(&dp.0)?)
}
