//! The finer steps a study composes beyond the commands, on an assembled car ([`Powertrain`])
//! and a trace: the DP under any switches (with engine and gear states, SOC-dependent), forward
//! runs under any toggles, many controllers on one prepared cycle, the DP's costate and its
//! fuel against the end SOC, rules read off a DP run, a full-throttle run.
//!
//! The commands ([`optimize`](crate::optimize), [`simulate`](crate::simulate), ...) take a
//! [`Vehicle`](crate::Vehicle) and write what the CLI writes; these take the car itself
//! (edited, resized, one of many) and give the typed runs only, so an experiment that runs
//! thousands of them pays for no JSON.

use crate::{
    AccelRun, AccelSettings, Controller, DeriveKind, DpEndFuel, DpRun, GearMode, HorizonGridRun,
    ModesRun, OperatingPoint, PmpRun, Powertrain, Result, RuleRun, SimOptions, SimResult, Toggles,
    Trace,
};
use problem::ModeSpec;

/// What a DP on an assembled car runs with.
///
/// ```
/// use hybrid_ems::{dp_on, DpSpec, Powertrain, Toggles, Trace};
/// let civic = hybrid_ems::Vehicle::load("civic_ima_mt")?.into_powertrain()?;
/// let ece = hybrid_ems::Cycle::load("ece")?;
/// let spec = DpSpec { toggles: Toggles::model("V").unwrap(), grid_j: 1000.0, ..DpSpec::default() };
/// let run = dp_on(&civic, ece.trace(), &spec, "V")?;
/// assert!(run.result().fuel_g > 0.0);
/// # Ok::<(), hybrid_ems::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DpSpec {
    /// The model's switches.
    pub toggles: Toggles,
    /// Energy grid step in J (= control step in W over 1 s).
    pub grid_j: f64,
    /// Which gear each step drives in.
    pub gear: GearMode,
    /// Where the car cannot follow the trace, drive the step at the most it gives and report
    /// the shortfall, instead of failing.
    pub best_effort: bool,
}

impl Default for DpSpec {
    /// `problem`'s defaults: model switches at their defaults, 100 J, the cycle's gears.
    fn default() -> Self {
        let p = problem::Spec::default();
        Self {
            toggles: p.toggles,
            grid_j: p.grid_j,
            gear: GearMode::Cycle,
            best_effort: p.best_effort,
        }
    }
}

impl DpSpec {
    fn lower(&self) -> problem::Spec {
        problem::Spec {
            toggles: self.toggles,
            grid_j: self.grid_j,
            gear: self.gear.lower(),
            best_effort: self.best_effort,
        }
    }
}

/// The one-state DP optimum of `car` on `trace` as `spec` says; `label` names the model in
/// the result.
pub fn dp_on(car: &Powertrain, trace: &Trace, spec: &DpSpec, label: &str) -> Result<DpRun> {
    Ok(DpRun(problem::optimize_named(
        car,
        trace,
        &spec.lower(),
        label,
    )?))
}

/// [`dp_on`] with the battery's SOC dependence inside the DP: its costs at `nodes` SOCs.
pub fn dp_soc_dependent_on(
    car: &Powertrain,
    trace: &Trace,
    spec: &DpSpec,
    nodes: usize,
    label: &str,
) -> Result<DpRun> {
    Ok(DpRun(problem::optimize_soc_dependent(
        car,
        trace,
        &spec.lower(),
        nodes,
        label,
    )?))
}

/// [`dp_on`] with the engine (and the gear) as DP states, as `modes` says.
pub fn dp_modes_on(
    car: &Powertrain,
    trace: &Trace,
    spec: &DpSpec,
    modes: &ModeSpec,
    label: &str,
) -> Result<ModesRun> {
    let r = problem::optimize_modes(car, trace, &spec.lower(), modes, label, None)?;
    Ok(ModesRun {
        run: DpRun(r.run),
        engine_on: r.engine_on,
        gear_state: r.gear_state,
        modes: r.modes,
    })
}

/// `car` driven over `trace` as a conventional one under the toggles `t` (the CLI's
/// `simulate` without controller is `t = Toggles::CONVENTIONAL`): the totals and the
/// operating point of every step.
pub fn simulate_conventional(
    car: &Powertrain,
    trace: &Trace,
    t: &Toggles,
) -> Result<(SimResult, Vec<OperatingPoint>)> {
    Ok(drivetrain::simulate_conventional(car, trace, t)?)
}

/// A forward run of a fresh copy of `controller` (its state starts anew) over `trace` under
/// the toggles `t`.
pub fn simulate_rules(
    car: &Powertrain,
    trace: &Trace,
    controller: &Controller,
    t: &Toggles,
    opts: &SimOptions,
) -> Result<RuleRun> {
    let mut c = controller.0.clone_box();
    Ok(rules::simulate(car, trace, c.as_mut(), t, opts)?)
}

/// A cycle made ready for many forward runs of one car under one model: gears filled,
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

    /// The receding-horizon DP (previews of `horizon_s`, A-ECMS's terminal price around
    /// `s0_g_per_j`) driven on the DP's own model of this cycle on the `grid_j` grid: the
    /// state moves as the controls say and each step costs what the DP's cost matrix says,
    /// so its fuel compares exactly with the DP's on that grid (equal when the preview
    /// covers the cycle).
    pub fn horizon_on_grid(
        &self,
        horizon_s: f64,
        grid_j: f64,
        s0_g_per_j: f64,
    ) -> Result<HorizonGridRun> {
        let mut h = rules::HorizonDp::new(horizon_s, s0_g_per_j);
        h.grid_j = grid_j;
        Ok(h.on_grid(&self.prep)?)
    }

    /// The cycle as prepared.
    pub fn trace(&self) -> &Trace {
        self.prep.cycle()
    }
}

/// Prepares `trace` for forward runs of `car` under `t` (in the cycle's gears) and hands
/// the prepared runs to `work`.
pub fn with_prepared<R>(
    car: &Powertrain,
    trace: &Trace,
    t: &Toggles,
    opts: &SimOptions,
    work: impl FnOnce(&PreparedRuns<'_>) -> Result<R>,
) -> Result<R> {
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

/// Rules of `kind` read off `dp`, the DP optimum of `car` on `trace` under `t`: the
/// controller and the report in words. ECMS kinds are priced by [`crate::derive_from`], which
/// also runs them; here only the rule tables are read (`kind` a torque or power split).
pub fn derive_rules_on(
    car: &Powertrain,
    trace: &Trace,
    kind: DeriveKind,
    t: &Toggles,
    dp: &DpRun,
) -> Result<(Controller, String)> {
    let rule_kind = match kind {
        DeriveKind::TorqueSplit => rules::RuleKind::TorqueSplit,
        DeriveKind::PowerSplit => rules::RuleKind::PowerSplit,
        DeriveKind::Ecms | DeriveKind::AEcms => {
            return Err(crate::Error::Internal(format!(
                "derive_rules_on reads rule tables; {kind:?} is priced by derive_from"
            )))
        }
    };
    let d = rules::derive(
        car,
        trace,
        &dp.0,
        rule_kind,
        t,
        &rules::DeriveOptions::default(),
    )?;
    crate::finite("derive", &d.controller)?;
    Ok((Controller(d.controller), d.report))
}

/// A full-throttle run of `car` from standstill under `settings`.
pub fn accelerate_on(car: &Powertrain, settings: &AccelSettings) -> Result<AccelRun> {
    Ok(performance::accelerate(car, settings)?)
}

/// The per-step CSV of a forward run (what `simulate --trajectory` writes for it).
pub fn rule_trajectory_csv(run: &RuleRun) -> Vec<u8> {
    rules::trajectory_csv(run).into_bytes()
}
