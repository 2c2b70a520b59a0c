//! `power_split`: mode regions on the drive power P_v (thesis §6.1), the thesis's five
//! regions and linear laws by default.

use crate::context::{Context, Decision};
use crate::controller::Controller;
use crate::error::RulesError;
use crate::regions::{self, Axis, Region, RegionMode};
use components::Kind;
use serde::{Deserialize, Serialize};

/// The power-split controller of thesis §6.1.
///
/// Braking (P_v < 0) is BER, standstill IS; the driving range is cut into regions on P_v.
/// The default is the thesis's table:
///
/// | P_v | mode | motor |
/// |---|---|---|
/// | < 0 | BER | P_em = P_v − P_drag (our P_v is already net of drag) |
/// | 0 … 5.2 kW | M | P_em = P_v |
/// | 5.2 … 12 kW | CH | P_em = −0.4 (P_v − 1000 W) |
/// | 12 … 25 kW | E | 0 |
/// | > 25 kW | MA | P_em = 0.66 (P_v − 25 000 W) |
///
/// Laws are clamped to what motor and battery can do at the step's speed.
///
/// ```
/// use rules::{Controller, PowerSplit};
/// let json = serde_json::to_string(&(Box::new(PowerSplit::default()) as Box<dyn Controller>)).unwrap();
/// assert!(json.starts_with(r#"{"type":"power_split","regions":[{"below":5200.0,"mode":"motor_only"}"#));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PowerSplit {
    /// Regions of the driving range (P_v ≥ 0) in increasing P_v; laws in W.
    pub regions: Vec<Region>,
    /// The layout kind (`architecture.type`) the rules were derived on, which `derive`
    /// writes: their regions and laws hold on that drive line only, so a run on another
    /// layout is refused. Left out (hand-written or built-in rules), any layout.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub derived_on: Option<String>,
}

impl Default for PowerSplit {
    fn default() -> Self {
        Self {
            regions: vec![
                Region::new(RegionMode::MotorOnly, Some(5_200.0)),
                Region::with_law(RegionMode::Charge, Some(12_000.0), -0.4, 400.0),
                Region::new(RegionMode::Engine, Some(25_000.0)),
                Region::with_law(RegionMode::Assist, None, 0.66, -0.66 * 25_000.0),
            ],
            derived_on: None,
        }
    }
}

#[typetag::serde(name = "power_split")]
impl Controller for PowerSplit {
    fn decide(&mut self, ctx: &Context, _step: &dyn drivetrain::StepModel) -> Decision {
        regions::decide(&self.regions, Axis::Power, ctx)
    }
    fn validate(&self) -> Result<(), RulesError> {
        regions::validate("power_split", &self.regions)
    }
    fn fits(&self, layout: &crate::LayoutFacts) -> Result<(), String> {
        regions::fits(self.derived_on.as_deref(), layout)
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
    fn tag(&self) -> &'static str {
        "power_split"
    }
    fn describe(&self) -> String {
        regions::describe("power split (regions on P_v)", &self.regions, Axis::Power)
    }
}

inventory::submit! {
    Kind { tag: "power_split", role: "controller", summary: "rule-based: mode regions on drive power with linear laws (thesis 6.1)" }
}
