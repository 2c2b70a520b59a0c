//! The controller role: a registered, serializable kind that turns a [`Context`] into a
//! [`Decision`] each step.

use crate::context::{Context, Decision};
use crate::drive::RunStart;
use crate::error::RulesError;
use drivetrain::{Freedoms, Layout, Powertrain, StepModel};

/// What a controller may ask of a layout before it drives it: the layout's kind and what it
/// leaves free, as the layout itself reports them (no controller names a layout's parts).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LayoutFacts {
    /// The layout's kind, its tag in the vehicle file (`parallel`, `cvt`, `power_split`).
    pub kind: &'static str,
    /// What the layout leaves free beyond the battery power.
    pub freedoms: Freedoms,
}

impl LayoutFacts {
    /// The facts of `layout`, the car `car` under some model.
    pub fn of(car: &Powertrain, layout: &dyn Layout) -> Self {
        Self {
            kind: car.layout_kind(),
            freedoms: layout.freedoms(),
        }
    }
}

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
    /// [`fits`](Controller::fits) and [`reset`](Controller::reset). A controller that knows the car (A-ECMS's
    /// kinetic-energy target) or plans on a preview of the route (the horizon DP) takes it
    /// from `start` here; the default reads nothing.
    fn prepare(&mut self, start: &RunStart<'_>) -> Result<(), RulesError> {
        let _ = start;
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
    /// Whether this controller can drive a layout with these facts; the error says why not
    /// (what the controller needs and what the layout lacks), and the simulator refuses the
    /// run. Every layout by default.
    fn fits(&self, layout: &LayoutFacts) -> Result<(), String> {
        let _ = layout;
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
