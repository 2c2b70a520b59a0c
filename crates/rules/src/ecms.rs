//! Equivalent-consumption minimisation: `ecms` (a constant equivalence factor), `a_ecms`
//! (the factor adapted to the SOC by a PI law) and PMP (the constant factor found by shooting
//! so that the run ends at its starting SOC).
//!
//! At every step the controller evaluates candidate machine powers through the step's model
//! and takes the one that minimises the Hamiltonian
//! `H = ṁ_f − s · P_s`, with `P_s` the battery's internal power (> 0 charging, so stored
//! energy earns a credit) and `s` the fuel-equivalent price of stored energy in g/J. For a
//! battery whose losses do not depend on the SOC, Pontryagin's costate is constant, so PMP
//! is ECMS with the one `s` that meets the final SOC; our cells' V_oc and R vary little over
//! the window (the SOC-dependent DP differs by 0.003 %), so a constant `s` is kept.
//!
//! References: G. Paganelli et al., "Equivalent consumption minimization strategy for
//! parallel hybrid powertrains", VTC 2002; S. Onori, L. Serrao, G. Rizzoni, *Hybrid Electric
//! Vehicles: Energy Management Strategies*, Springer 2016, ch. 5 (PMP) and 6 (A-ECMS).

use crate::context::{Context, Decision};
use crate::controller::Controller;
use crate::error::RulesError;
use components::Kind;
use drivetrain::StepModel;
use serde::{Deserialize, Serialize};

/// Machine powers tried per step between the machine's limits (plus zero and the whole
/// drive power).
pub const CANDIDATES: usize = 41;

/// The candidate that minimises `fuel − s·P_s` at this step; engine on and off as allowed.
pub(crate) fn minimise(ctx: &Context, step: &dyn StepModel, s_g_per_j: f64) -> Decision {
    minimise_priced(ctx, step, s_g_per_j, None)
}

/// As [`minimise`], the stored power `P_s` that `s` prices taken with the battery at
/// `price_soc` where given (the fuel is always the step's own, at the actual SOC).
///
/// The candidates are evaluated in one [`StepModel::machine_sweep`] per engine state (bit
/// for bit what `internal_for_machine` then `at` give), and only the chosen one again, for
/// the mode it drives in.
pub(crate) fn minimise_priced(
    ctx: &Context,
    step: &dyn StepModel,
    s_g_per_j: f64,
    price_soc: Option<f64>,
) -> Decision {
    let (lo, hi) = (ctx.motor_min_w, ctx.motor_max_w);
    let mut powers: Vec<f64> = (0..CANDIDATES)
        .map(|i| lo + (hi - lo) * i as f64 / (CANDIDATES - 1) as f64)
        .collect();
    powers.push(0.0);
    if ctx.drive_w > lo && ctx.drive_w < hi {
        // Motor only and full recovery sit exactly on the drive power.
        powers.push(ctx.drive_w + 1e-6 * ctx.drive_w.abs() + 1e-3);
        powers.push(ctx.drive_w);
    }
    // (H, machine power, engine on, internal power) of the best so far.
    let mut best: Option<(f64, f64, bool, f64)> = None;
    let mut evaluated = Vec::with_capacity(powers.len());
    for engine_on in [true, false] {
        if !engine_on && !ctx.engine_off_allowed {
            continue;
        }
        step.machine_sweep(&powers, engine_on, ctx.soc, &mut evaluated);
        for (&m, c) in powers.iter().zip(&evaluated) {
            let Some(c) = c else {
                continue;
            };
            let priced = price_soc
                .and_then(|soc| step.internal_for_machine(m, engine_on, soc).ok())
                .unwrap_or(c.internal_w);
            let h = c.fuel_g_s - s_g_per_j * priced;
            if best.is_none_or(|(b, ..)| h < b) {
                best = Some((h, m, engine_on, c.internal_w));
            }
        }
    }
    let Some((_, motor_w, engine_on, internal_w)) = best else {
        return Decision::engine(ctx);
    };
    let mode = step
        .at(internal_w, engine_on, ctx.soc)
        .map_or(drivetrain::Mode::E, |p| p.mode);
    Decision {
        mode,
        motor_w,
        engine_on,
    }
}

/// ECMS with a constant equivalence factor.
///
/// ```
/// let c: Box<dyn rules::Controller> =
///     serde_json::from_str(r#"{"type": "ecms", "equivalence_g_per_j": 1.0e-4}"#).unwrap();
/// assert_eq!(c.tag(), "ecms");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ecms {
    /// Fuel-equivalent price of stored battery energy, s (g/J).
    pub equivalence_g_per_j: f64,
}

#[typetag::serde(name = "ecms")]
impl Controller for Ecms {
    fn decide(&mut self, ctx: &Context, step: &dyn StepModel) -> Decision {
        minimise(ctx, step, self.equivalence_g_per_j)
    }
    fn validate(&self) -> Result<(), RulesError> {
        check_factor("ecms", "equivalence_g_per_j", self.equivalence_g_per_j)
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
    fn tag(&self) -> &'static str {
        "ecms"
    }
    fn describe(&self) -> String {
        format!(
            "ECMS: minimise fuel − s·P_s over {CANDIDATES} machine powers per step, s = {:.4e} g/J",
            self.equivalence_g_per_j
        )
    }
}

pub(crate) fn check_factor(kind: &'static str, field: &str, s: f64) -> Result<(), RulesError> {
    if s.is_finite() && (0.0..=1e-2).contains(&s) {
        Ok(())
    } else {
        Err(RulesError::Parameter {
            kind,
            field: field.to_string(),
            rule: format!(
                "must be a price of stored energy in [0, 0.01] g/J, got {}",
                interp::Shown(s)
            ),
        })
    }
}

/// Adaptive ECMS: `s(t) = s₀ · (1 + k_p e + k_i ∫e dt)` with the SOC error
/// `e = SOC_target(v) − SOC`, the PI adaptation of Onori, Serrao & Rizzoni written relative
/// to `s₀`, so the gains are dimensionless per unit of SOC (and per second for `k_i`).
///
/// The target is the reference SOC lowered by the energy a stop from the current speed will
/// bring back ([`Recovery`](crate::kinetic::Recovery): the car's own brake energy recovery
/// through a stop at `stop_decel_m_s2`), so the battery keeps room for it and the last stop
/// of a cycle brings the SOC back to the reference instead of above it (Ambühl & Guzzella
/// 2009). With `kinetic_target: false` the target is the reference SOC itself. It sustains
/// the charge with no knowledge of the cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AEcms {
    /// The factor at the reference SOC, s₀ (g/J), e.g. the DP's price on a training cycle.
    pub equivalence_g_per_j: f64,
    /// SOC the factor steers to; `None` (left out): the SOC at the run's first step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub soc_ref: Option<f64>,
    /// Proportional gain per unit of SOC.
    #[serde(default = "default_kp")]
    pub kp: f64,
    /// Integral gain per unit of SOC and second.
    #[serde(default = "default_ki")]
    pub ki_per_s: f64,
    /// Lower the target by the energy a stop from the current speed returns.
    #[serde(default = "default_kinetic")]
    pub kinetic_target: bool,
    /// The deceleration (m/s²) of the nominal stop whose recovery the target keeps room for.
    #[serde(default = "default_decel")]
    pub stop_decel_m_s2: f64,
    #[serde(skip)]
    state: Option<(f64, f64)>,
    /// The recovery by speed and the battery's capacity, read off the car before a run.
    #[serde(skip)]
    recovery: Option<(crate::kinetic::Recovery, f64)>,
}

fn default_kp() -> f64 {
    40.0
}
fn default_ki() -> f64 {
    0.02
}
fn default_kinetic() -> bool {
    true
}
fn default_decel() -> f64 {
    1.0
}

impl AEcms {
    /// With the documented defaults (k_p = 40, k_i = 0.02 /s, kinetic-energy target at a
    /// 1 m/s² stop) around `s₀`.
    pub fn new(equivalence_g_per_j: f64) -> Self {
        Self {
            equivalence_g_per_j,
            soc_ref: None,
            kp: default_kp(),
            ki_per_s: default_ki(),
            kinetic_target: default_kinetic(),
            stop_decel_m_s2: default_decel(),
            state: None,
            recovery: None,
        }
    }

    /// The factor for this step (the SOC and speed now), the error integrated: one call per
    /// 1 s step, in order (the first call fixes the reference SOC where none is given).
    pub(crate) fn factor(&mut self, soc: f64, speed_m_s: f64) -> f64 {
        let (soc_ref, integral) = *self.state.get_or_insert((self.soc_ref.unwrap_or(soc), 0.0));
        let error = self.target(soc_ref, speed_m_s) - soc;
        // 1 s steps: the integral is the sum of the errors so far.
        let s = self.equivalence_g_per_j * (1.0 + self.kp * error + self.ki_per_s * integral);
        self.state = Some((soc_ref, integral + error));
        s.max(0.0)
    }

    /// The terminal cost this law prices the end of a receding-horizon DP's window with:
    /// the factor integrated over the stored energy,
    /// `s₀ (1 + k_i ∫e dt) Δ + s₀ k_p Δ² / (2 E_cap)` (g) for the energy `Δ` (J) short of the
    /// target at the window end's speed, so the marginal price of the window's last joule
    /// is the factor this law would set there. The error now is integrated as
    /// [`AEcms::factor`] integrates it.
    pub(crate) fn terminal(
        &mut self,
        soc: f64,
        speed_m_s: f64,
        end_speed_m_s: f64,
        energy_capacity_j: f64,
    ) -> crate::horizon_plan::Terminal {
        let (soc_ref, integral) = *self.state.get_or_insert((self.soc_ref.unwrap_or(soc), 0.0));
        let error = self.target(soc_ref, speed_m_s) - soc;
        self.state = Some((soc_ref, integral + error));
        let s0 = self.equivalence_g_per_j;
        crate::horizon_plan::Terminal {
            target_soc: self.target(soc_ref, end_speed_m_s),
            linear_g_per_j: (s0 * (1.0 + self.ki_per_s * integral)).max(0.0),
            curvature_g_per_j2: s0 * self.kp / (2.0 * energy_capacity_j),
        }
    }

    /// The SOC the factor steers to at `speed_m_s`.
    fn target(&self, soc_ref: f64, speed_m_s: f64) -> f64 {
        match &self.recovery {
            Some((r, e_cap)) => soc_ref - r.at(speed_m_s) / e_cap,
            None => soc_ref,
        }
    }
}

#[typetag::serde(name = "a_ecms")]
impl Controller for AEcms {
    fn decide(&mut self, ctx: &Context, step: &dyn StepModel) -> Decision {
        let s = self.factor(ctx.soc, ctx.speed_m_s);
        minimise(ctx, step, s)
    }
    fn reset(&mut self) {
        self.state = None;
    }
    fn prepare(&mut self, start: &crate::RunStart<'_>) -> Result<(), RulesError> {
        self.recovery = None;
        if self.kinetic_target {
            let e_cap = start.car().battery().map_or(1.0, |b| b.energy_capacity_j);
            let soc = self.soc_ref.unwrap_or(start.soc_start());
            let r = crate::kinetic::Recovery::of(start, self.stop_decel_m_s2, soc)?;
            self.recovery = Some((r, e_cap));
        }
        Ok(())
    }
    fn validate(&self) -> Result<(), RulesError> {
        check_factor("a_ecms", "equivalence_g_per_j", self.equivalence_g_per_j)?;
        let bad = |field: &str, rule: &str| RulesError::Parameter {
            kind: "a_ecms",
            field: field.to_string(),
            rule: rule.to_string(),
        };
        if let Some(r) = self.soc_ref {
            if !(r.is_finite() && (0.0..=1.0).contains(&r)) {
                return Err(bad("soc_ref", "must be a SOC in [0, 1]"));
            }
        }
        if !(self.kp.is_finite() && (0.0..=1e3).contains(&self.kp)) {
            return Err(bad("kp", "must be in [0, 1000]"));
        }
        if !(self.ki_per_s.is_finite() && (0.0..=10.0).contains(&self.ki_per_s)) {
            return Err(bad("ki_per_s", "must be in [0, 10] per second"));
        }
        if !(self.stop_decel_m_s2.is_finite() && (0.1..=10.0).contains(&self.stop_decel_m_s2)) {
            return Err(bad("stop_decel_m_s2", "must be in [0.1, 10] m/s²"));
        }
        Ok(())
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
    fn tag(&self) -> &'static str {
        "a_ecms"
    }
    fn describe(&self) -> String {
        let target = if self.kinetic_target {
            format!(
                "SOC_ref less what a {} m/s² stop from the current speed recovers",
                self.stop_decel_m_s2
            )
        } else {
            "SOC_ref".to_string()
        };
        format!(
            "A-ECMS: s = s0 (1 + {} e + {} ∫e dt), e = target − SOC, target = {target}; s0 = {:.4e} g/J, SOC_ref {}",
            self.kp,
            self.ki_per_s,
            self.equivalence_g_per_j,
            self.soc_ref
                .map_or_else(|| "the starting SOC".to_string(), |r| format!("{r}"))
        )
    }
}

/// SOC step of the central difference that reads the DP costate off the optimum's end.
pub const COSTATE_DELTA_SOC: f64 = 0.01;

/// The equivalence factor `s` (s₀ for A-ECMS) from the DP optimum `dp` of a training cycle:
/// the DP costate, i.e. its marginal price of stored energy `∂(fuel)/∂E_end` at the start
/// SOC, by central difference over ±[`COSTATE_DELTA_SOC`] (one forward pass for all end
/// SOCs, [`crate::dp_fuel_by_end_soc`]).
pub fn equivalence_from_dp(dp: &problem::Run) -> Result<f64, RulesError> {
    let s = crate::compare::dp_fuel_by_end_soc(dp)?.price(COSTATE_DELTA_SOC)?;
    check_factor("ecms", "equivalence_g_per_j", s)?;
    Ok(s)
}

inventory::submit! {
    Kind { tag: "ecms", role: "controller", summary: "equivalent consumption minimisation: per step the machine power minimising fuel - s x stored power, s constant" }
}
inventory::submit! {
    Kind { tag: "a_ecms", role: "controller", summary: "adaptive ECMS: the equivalence factor steered to a reference SOC by a PI law (Onori, Serrao, Rizzoni)" }
}
