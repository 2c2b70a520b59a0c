//! Why a rule-based run or a derivation cannot be done; every variant names the cause.

use drivetrain::{Infeasible, StepError};

/// A rule-based simulation or derivation that failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RulesError {
    /// The vehicle has no motor and battery to control.
    #[error("{0} has no motor and battery: there is nothing for a controller to split")]
    NotHybrid(String),
    /// The cycle does not fit the vehicle (gears).
    #[error("{0}")]
    Cycle(String),
    /// A step the car cannot drive whatever the control (the trace asks too much).
    #[error("{cycle}: {source}")]
    Step {
        /// Cycle name.
        cycle: String,
        /// The step and the limit.
        source: StepError,
    },
    /// Every fallback failed at a step (should not happen on a drivable cycle).
    #[error(
        "{cycle}: t = {k} s (SOC {soc:.3}): no feasible operating point near the controller's decision: {reason}"
    )]
    NoFeasiblePoint {
        /// Cycle name.
        cycle: String,
        /// Step.
        k: usize,
        /// The battery's SOC at the step.
        soc: f64,
        /// The limit the controller's own decision broke.
        reason: Infeasible,
    },
    /// A controller's parameters make no sense.
    #[error("controller {kind}: {field}: {rule}")]
    Parameter {
        /// The controller's kind tag.
        kind: &'static str,
        /// Which parameter (JSON path inside the controller).
        field: String,
        /// The rule broken.
        rule: String,
    },
    /// The controller cannot drive the vehicle's layout.
    #[error("controller {controller} cannot drive {vehicle}: {reason}")]
    Mismatch {
        /// The controller's kind tag.
        controller: &'static str,
        /// The vehicle's name.
        vehicle: String,
        /// What the controller needs that the layout lacks.
        reason: String,
    },
    /// A simulation option out of range.
    #[error("{field}: {rule}, got {}", interp::Shown(*.value))]
    Setting {
        /// Which option.
        field: &'static str,
        /// The rule.
        rule: &'static str,
        /// The value.
        value: f64,
    },
    /// The DP optimum could not be computed.
    #[error("{0}")]
    Optimize(String),
    /// A controller description that cannot be read.
    #[error("{origin}: {detail}")]
    Load {
        /// File or source.
        origin: String,
        /// What is wrong (serde's message with line and column).
        detail: String,
    },
    /// The DP result gives too little to derive rules from.
    #[error("cannot derive rules: {0}")]
    Derive(String),
    /// PMP's shooting found no costate whose run ends at the start SOC (the message says
    /// how near it came and why not nearer).
    #[error("PMP: {0}")]
    Pmp(String),
}
