//! `torque_split`: mode regions on the torque at the gearbox input T_mt (thesis §6.2).

use crate::context::{Context, Decision};
use crate::controller::Controller;
use crate::error::RulesError;
use crate::regions::{self, Axis, Region, RegionMode};
use components::Kind;
use serde::{Deserialize, Serialize};

/// The torque-split controller of thesis §6.2: regions on T_mt = P_v / ω, laws giving the
/// motor torque T_em = slope · T_mt + intercept (N·m).
///
/// The thesis's table survives only in part (motor only below about 25 N·m, charging between
/// about 25 and 65 N·m); the default here is what [`crate::derive()`] finds (default options)
/// from the DP optimum of the Civic IMA (model V, 100 J grid) on the NEDC, rounded:
///
/// | T_mt | mode | motor torque |
/// |---|---|---|
/// | < 0 | BER | all the braking torque the motor can take |
/// | 0 … 12.5 N·m | M | T_em = T_mt |
/// | 12.5 … 35 N·m | CH | T_em = 0.15 T_mt − 18.7 N·m |
/// | 35 … 95 N·m | E | 0 |
/// | > 95 N·m | MA | T_em = 0.93 T_mt − 92.3 N·m |
///
/// ```
/// use rules::{Controller, TorqueSplit};
/// let c: Box<dyn Controller> = serde_json::from_str(
///     r#"{"type": "torque_split", "regions": [{"below": 25, "mode": "motor_only"},
///         {"below": 65, "mode": "charge", "slope": 0, "intercept": -20}, {"mode": "engine"}]}"#).unwrap();
/// assert!(c.validate().is_ok());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TorqueSplit {
    /// Regions of the driving range (T_mt ≥ 0) in increasing T_mt; laws in N·m.
    pub regions: Vec<Region>,
    /// The layout kind (`architecture.type`) the rules were derived on, which `derive`
    /// writes: their regions and laws hold on that drive line only, so a run on another
    /// layout is refused. Left out (hand-written or built-in rules), any layout.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub derived_on: Option<String>,
}

impl Default for TorqueSplit {
    fn default() -> Self {
        Self {
            regions: vec![
                Region::new(RegionMode::MotorOnly, Some(12.5)),
                Region::with_law(RegionMode::Charge, Some(35.0), 0.15, -18.7),
                Region::new(RegionMode::Engine, Some(95.0)),
                Region::with_law(RegionMode::Assist, None, 0.93, -92.3),
            ],
            derived_on: None,
        }
    }
}

#[typetag::serde(name = "torque_split")]
impl Controller for TorqueSplit {
    fn decide(&mut self, ctx: &Context, _step: &dyn drivetrain::StepModel) -> Decision {
        regions::decide(&self.regions, Axis::Torque, ctx)
    }
    fn validate(&self) -> Result<(), RulesError> {
        regions::validate("torque_split", &self.regions)
    }
    fn fits(&self, layout: &crate::LayoutFacts) -> Result<(), String> {
        regions::fits(self.derived_on.as_deref(), layout)
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
    fn tag(&self) -> &'static str {
        "torque_split"
    }
    fn describe(&self) -> String {
        regions::describe(
            "torque split (regions on T_mt)",
            &self.regions,
            Axis::Torque,
        )
    }
}

inventory::submit! {
    Kind { tag: "torque_split", role: "controller", summary: "rule-based: mode regions on gearbox-input torque with linear laws (thesis 6.2)" }
}
