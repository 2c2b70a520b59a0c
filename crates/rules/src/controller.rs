//! The controller role: a registered, serializable kind that turns a [`Context`] into a
//! [`Decision`] each step.

use crate::context::{Context, Decision};
use crate::error::RulesError;
use crate::simulate::Prepared;
use drivetrain::StepModel;

/// A rule-based energy-management controller.
///
/// Each kind is registered with [`typetag`] under a snake_case tag and with
/// [`components::Kind`] (role `"controller"`), so a user writes one in JSON:
///
/// ```
/// let c: Box<dyn rules::Controller> = serde_json::from_str(r#"{"type": "power_split"}"#).unwrap();
/// assert_eq!(c.tag(), "power_split");
/// ```
///
/// `decide` takes `&mut self` so a controller may keep state from step to step (the
/// charge-sustaining hysteresis, thesis §6.1.2); `reset` clears it before a run. Besides the
/// [`Context`] it gets the step itself, through which it may evaluate candidate controls
/// ([`StepModel::at`], [`StepModel::internal_for_machine`]) as an equivalent-consumption
/// controller does.
#[typetag::serde(tag = "type")]
pub trait Controller: Send + Sync + std::fmt::Debug {
    /// The decision for one step.
    fn decide(&mut self, ctx: &Context, step: &dyn StepModel) -> Decision;
    /// Forgets any state; called before every run.
    fn reset(&mut self) {}
    /// Reads what it needs of the run ahead; called before every run, after
    /// [`reset`](Controller::reset). A controller that knows the car (A-ECMS's
    /// kinetic-energy target) or plans on a preview of the route (the horizon DP) takes it
    /// from `prep` here; the default reads nothing.
    fn prepare(&mut self, prep: &Prepared<'_>) -> Result<(), RulesError> {
        let _ = prep;
        Ok(())
    }
    /// Sets the preview horizon (s) of a controller that plans over one (the horizon DP,
    /// `--horizon-s` on the command line); the others refuse, naming their kind. The value
    /// is checked by [`validate`](Controller::validate).
    fn set_horizon_s(&mut self, horizon_s: f64) -> Result<(), RulesError> {
        let _ = horizon_s;
        Err(RulesError::Parameter {
            kind: self.tag(),
            field: "horizon_s".to_string(),
            rule: "only a horizon_dp controller takes a preview horizon".to_string(),
        })
    }
    /// Checks the parameters; the simulator refuses a controller that fails.
    fn validate(&self) -> Result<(), RulesError> {
        Ok(())
    }
    /// A copy behind a new box.
    fn clone_box(&self) -> Box<dyn Controller>;
    /// The kind's JSON tag.
    fn tag(&self) -> &'static str;
    /// A human-readable listing of the rules.
    fn describe(&self) -> String;
}

impl Clone for Box<dyn Controller> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
