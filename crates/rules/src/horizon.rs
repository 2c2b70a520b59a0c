//! `horizon_dp`: receding-horizon dynamic programming, the predictive controller between
//! A-ECMS (a horizon of one step) and the full DP (a horizon of the whole cycle).
//!
//! With the route previewed `H` seconds ahead (what a navigation system gives: the speeds,
//! so the drivetrain's demand of every step), at every step the controller solves the DP
//! of the next `H` steps from the battery's present state on the DP's own energy grid and
//! cost matrix ([`problem::build_on`], [`dp::end_costs`], [`dp::solve`]), and applies the
//! first control.
//!
//! The window's end is priced by a terminal cost on the stored energy it ends with: the
//! price law of A-ECMS ([`crate::AEcms`], the `price` field) integrated over the energy,
//! `φ(E) = s₀ (1 + k_i ∫e dt) Δ + s₀ k_p Δ² / (2 E_cap)` for the energy `Δ = E_T − E` short
//! of the kinetic-energy target `E_T` at the speed the preview shows at the window's end,
//! so the marginal price of the window's last joule is the equivalence factor A-ECMS would
//! set there; `s₀` is the DP costate on a training cycle ([`crate::equivalence_from_dp`]).
//! One forward pass gives the least fuel to every end state of the window, the end state
//! with the least fuel plus `φ` is chosen, and the window is solved to it. A horizon of one
//! step is then A-ECMS on the DP's grid, the whole cycle is the DP, and in between the
//! preview sees the demand ahead and the target where the window ends. (The curvature is
//! what couples the window's steps: the DP's costs do not depend on the state, so under a
//! linear terminal cost, `k_p = 0`, a window short of the cycle's end splits into its
//! steps and acts as ECMS on the grid whatever its length.)
//!
//! When the window reaches the cycle's end the preview holds the whole rest of the trip:
//! the window must then end at the start SOC exactly, as the DP does (where that state can
//! no longer be reached, the terminal price again). By the principle of optimality the tail
//! of the optimal path is optimal from every state on it (R. Bellman, *Dynamic
//! Programming*, 1957), so that window is solved once and followed while the battery stays
//! on its path, and re-solved only where it leaves it (`reuse_tail: false` re-solves every
//! step, for the test that both agree). With `H` covering the cycle the first window is
//! the DP's own problem, and on the DP's model ([`HorizonDp::on_grid`]) the controller
//! drives the DP optimum. In a forward run the plant is the simulator (the battery at its
//! actual SOC, no power thrown away to round onto the grid), so it leaves the plan by up to
//! a grid step's energy per step and is re-planned from where it is. On the power split the
//! controllers' decision, a machine power within the view's range (EM2's, zero at a
//! standstill), cannot say "charge at a standstill", which the DP plans there: such a step
//! of a forward run falls back to idling.
//!
//! References on predictive energy management with DP over a preview: M. Back, M. Simons,
//! F. Kirschbaum, V. Krebs, "Predictive control of drivetrains", IFAC World Congress 2002;
//! H. A. Borhan, A. Vahidi, A. M. Phillips, M. L. Kuang, I. V. Kolmanovsky, S. Di Cairano,
//! "MPC-based energy management of a power-split hybrid electric vehicle", IEEE TCST 20(3),
//! 2012; A. Sciarretta, L. Guzzella, "Control of hybrid electric vehicles", IEEE Control
//! Systems Magazine 27(2), 2007.

use crate::context::{Context, Decision};
use crate::controller::{Controller, LayoutFacts};
use crate::drive::RunStart;
use crate::ecms::AEcms;
use crate::error::RulesError;
use crate::horizon_plan::{Planner, Terminal};
use crate::simulate::Prepared;
use components::Kind;
use drivetrain::{Query, StepModel};
use serde::{Deserialize, Serialize};

/// The receding-horizon DP controller.
///
/// ```
/// let c: Box<dyn rules::Controller> = serde_json::from_str(
///     r#"{"type": "horizon_dp", "horizon_s": 30, "price": {"equivalence_g_per_j": 7.0e-5}}"#,
/// ).unwrap();
/// assert_eq!(c.tag(), "horizon_dp");
/// ```
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HorizonDp {
    /// The preview (s): how many 1 s steps each window holds, from 1 to the whole cycle
    /// (a horizon past the cycle's end plans to the end).
    pub horizon_s: f64,
    /// The law of the terminal price: A-ECMS's factor, its fields and defaults.
    pub price: AEcms,
    /// The energy grid (J; the DP's 100 J by default).
    #[serde(default = "default_grid")]
    pub grid_j: f64,
    /// Follow the solved tail once the window reaches the cycle's end (re-solving only where
    /// the battery leaves its path); `false` re-solves every step.
    #[serde(default = "default_reuse")]
    pub reuse_tail: bool,
    #[serde(skip)]
    plan: Option<Planner>,
}

fn default_grid() -> f64 {
    100.0
}
fn default_reuse() -> bool {
    true
}

/// What a run of the horizon DP applied, step by step, on the DP's grid.
#[derive(Debug, Clone, PartialEq)]
pub struct HorizonTrace {
    /// The control (index into the problem's `controls_w`) each step applied.
    pub controls: Vec<usize>,
    /// Battery internal power of each control (W).
    pub controls_w: Vec<f64>,
    /// The fuel the DP's cost matrix gives for the controls applied (g), summed in order.
    pub planned_fuel_g: f64,
    /// Windows solved over the run (one per step, fewer where a tail was followed).
    pub solves: usize,
}

/// The horizon DP driven on the DP's own model ([`HorizonDp::on_grid`]): the state moves
/// exactly as the controls say and every step costs what the DP's cost matrix says.
#[derive(Debug, Clone, PartialEq)]
pub struct HorizonGridRun {
    /// Controls, fuel and windows solved.
    pub trace: HorizonTrace,
    /// The grid state at every sample (n_steps + 1).
    pub states: Vec<usize>,
    /// SOC at the start.
    pub soc_start: f64,
    /// SOC at the end.
    pub soc_end: f64,
}

impl HorizonDp {
    /// A horizon of `horizon_s` seconds, the terminal price A-ECMS's around `s₀` (g/J) with
    /// its default gains, on the 100 J grid.
    pub fn new(horizon_s: f64, s0_g_per_j: f64) -> Self {
        Self {
            horizon_s,
            price: AEcms::new(s0_g_per_j),
            grid_j: default_grid(),
            reuse_tail: default_reuse(),
            plan: None,
        }
    }

    /// What the last run applied (`None` before a run).
    pub fn trace(&self) -> Option<HorizonTrace> {
        self.plan.as_ref().map(Planner::trace)
    }

    /// The horizon DP on the DP's own model of `prep`'s cycle (the problem
    /// [`problem::build_on`] gives on its layout at its start SOC: the DP's grid, cost
    /// matrix, start and end): what the preview gains, with nothing between plan and plant.
    /// With the horizon covering the cycle the controls are the DP's and the fuel its
    /// optimum, bit for bit.
    pub fn on_grid(&self, prep: &Prepared<'_>) -> Result<HorizonGridRun, RulesError> {
        let mut c = self.clone();
        c.validate()?;
        c.reset();
        c.prepare(&prep.start())?;
        let mut plan = c
            .plan
            .take()
            .ok_or_else(|| RulesError::Optimize("horizon_dp: not prepared".into()))?;
        let cycle = prep.cycle();
        let (x0, u_steps) = (plan.problem.grid.x0, plan.problem.grid.u_steps.clone());
        let mut x = x0;
        let mut states = Vec::with_capacity(cycle.n_steps() + 1);
        states.push(x);
        for k in 0..cycle.n_steps() {
            let t = c.terminal(&plan, k, plan.soc(x), cycle.step(k).speed_m_s, cycle);
            let j = plan.control(k, x, t)?;
            x = usize::try_from(x as i64 + u_steps[j]).map_err(|_| {
                RulesError::Optimize(format!("horizon DP left the grid at t = {k} s"))
            })?;
            states.push(x);
        }
        Ok(HorizonGridRun {
            trace: plan.trace(),
            soc_start: plan.soc(x0),
            soc_end: plan.soc(x),
            states,
        })
    }

    fn steps(&self) -> usize {
        self.horizon_s.round() as usize
    }

    /// The terminal cost of the window that starts at step `k` (SOC and speed now), its end
    /// at the speed the preview shows there.
    fn terminal(
        &mut self,
        plan: &Planner,
        k: usize,
        soc: f64,
        speed_m_s: f64,
        cycle: &cycles::Cycle,
    ) -> Terminal {
        let n = cycle.n_steps();
        let end = (k + plan.horizon()).min(n);
        let end_speed = cycle.speed_m_s.get(end).copied().unwrap_or(0.0);
        let e_cap = plan.problem.energy_capacity_j;
        self.price.terminal(soc, speed_m_s, end_speed, e_cap)
    }
}

#[typetag::serde(name = "horizon_dp")]
impl Controller for HorizonDp {
    fn decide(&mut self, ctx: &Context, step: &dyn StepModel) -> Decision {
        let Some(mut plan) = self.plan.take() else {
            return Decision::engine(ctx);
        };
        let t = self.terminal(&plan, ctx.k, ctx.soc, ctx.speed_m_s, &plan.problem.cycle);
        let x = plan.state(ctx.soc);
        let chosen = plan.control(ctx.k, x, t);
        let internal_w = chosen.map(|j| plan.problem.controls_w[j]);
        self.plan = Some(plan);
        let Ok(internal_w) = internal_w else {
            return Decision::engine(ctx);
        };
        // The planned battery power as the model drives it here, at the actual SOC: the
        // engine state and the machine power of that point.
        let query = |relaxed| Query {
            relaxed,
            max_waste_w: self.grid_j * (1.0 + 1e-9),
            ..Query::at_soc(ctx.soc)
        };
        match step
            .best(internal_w, &query(false))
            .or_else(|_| step.best(internal_w, &query(true)))
        {
            Ok(p) => Decision {
                mode: p.mode,
                motor_w: step.machine_w_of(&p),
                engine_on: p.engine_on,
            },
            Err(_) => Decision::engine(ctx),
        }
    }
    fn reset(&mut self) {
        self.plan = None;
        self.price.reset();
    }
    fn prepare(&mut self, start: &RunStart<'_>) -> Result<(), RulesError> {
        self.price.prepare(start)?;
        let spec = problem::Spec {
            grid_j: self.grid_j,
            gear: problem::GearMode::Cycle,
            best_effort: start.best_effort(),
            ..problem::Spec::default()
        };
        let problem = problem::build_on(
            start.car(),
            start.layout(),
            start.cycle(),
            &spec,
            start.soc_start(),
        )
        .map_err(|e| RulesError::Optimize(e.to_string()))?;
        self.plan = Some(Planner::new(problem, self.steps(), self.reuse_tail));
        Ok(())
    }
    fn set_horizon_s(&mut self, horizon_s: f64) -> Result<(), RulesError> {
        self.horizon_s = horizon_s;
        self.validate()
    }
    fn validate(&self) -> Result<(), RulesError> {
        let bad = |field: &str, rule: &str| RulesError::Parameter {
            kind: "horizon_dp",
            field: field.to_string(),
            rule: rule.to_string(),
        };
        self.price.validate().map_err(|e| match e {
            RulesError::Parameter { field, rule, .. } => bad(&format!("price.{field}"), &rule),
            other => other,
        })?;
        let h = self.horizon_s;
        if !(h.is_finite() && (1.0..=1e6).contains(&h) && h.fract() == 0.0) {
            return Err(bad(
                "horizon_s",
                "must be a whole number of seconds in [1, 1e6]",
            ));
        }
        if !(self.grid_j.is_finite() && (1.0..=100_000.0).contains(&self.grid_j)) {
            return Err(bad("grid_j", "must be in [1, 100000] J"));
        }
        Ok(())
    }
    fn fits(&self, layout: &LayoutFacts) -> Result<(), String> {
        // It decides what its price law (A-ECMS) would decide with, on the same layouts.
        self.price.fits(layout)
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
    fn tag(&self) -> &'static str {
        "horizon_dp"
    }
    fn describe(&self) -> String {
        format!(
            "receding-horizon DP: every step the DP over the next {} s on a {} J grid, the window's end priced by {} (the start SOC exactly once the window reaches the cycle's end), the first control applied",
            self.horizon_s,
            self.grid_j,
            self.price.describe()
        )
    }
}

inventory::submit! {
    Kind { tag: "horizon_dp", role: "controller", summary: "receding-horizon DP (Borhan et al., IEEE TCST 2012; Back et al., IFAC 2002): every step the DP over the next horizon_s seconds of the previewed route on the DP's grid, the window's end priced at A-ECMS's equivalence factor, the first control applied" }
}
