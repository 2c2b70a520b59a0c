//! The architecture role: how engine, motor and transmission are laid out.
//!
//! A layout is a registered kind like any component; the power-flow code asks it only how
//! the shaft speed is chosen, so a new layout that fits that question is one new file.

use components::{FieldError, Kind, Ratios, Transmission};
use serde::{Deserialize, Serialize};

/// How the engine/motor shaft speed is set at each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SpeedPolicy {
    /// Wheel speed times a gear ratio (prescribed, scheduled, or chosen per control).
    Gear,
    /// The engine's optimal operating line for its power, within the ratio range.
    EngineOol,
}

/// A drivetrain layout.
#[typetag::serde(tag = "type")]
pub trait Architecture: Send + Sync + std::fmt::Debug {
    /// Checks that the transmission suits the layout; paths relative to the vehicle file.
    fn check(&self, transmission: &dyn Transmission) -> Result<(), FieldError>;
    /// How shaft speed is chosen.
    fn speed_policy(&self) -> SpeedPolicy;
}

/// Engine and motor on one shaft, clutch and stepped gearbox (the Honda IMA).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parallel {}

#[typetag::serde(name = "parallel")]
impl Architecture for Parallel {
    fn check(&self, transmission: &dyn Transmission) -> Result<(), FieldError> {
        match transmission.ratios() {
            Ratios::Discrete(_) => Ok(()),
            _ => Err(FieldError::new(
                "transmission.type",
                "the parallel layout needs a stepped gearbox (use architecture \"cvt\" for a CVT)",
                "a continuous transmission",
            )),
        }
    }
    fn speed_policy(&self) -> SpeedPolicy {
        SpeedPolicy::Gear
    }
}

/// Engine and motor on one shaft driving a CVT whose ratio keeps the engine on its optimal
/// operating line (thesis Appendix G).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CvtOol {}

#[typetag::serde(name = "cvt")]
impl Architecture for CvtOol {
    fn check(&self, transmission: &dyn Transmission) -> Result<(), FieldError> {
        match transmission.ratios() {
            Ratios::Continuous { .. } => Ok(()),
            _ => Err(FieldError::new(
                "transmission.type",
                "the cvt layout needs a continuously variable transmission",
                "a stepped gearbox",
            )),
        }
    }
    fn speed_policy(&self) -> SpeedPolicy {
        SpeedPolicy::EngineOol
    }
}

inventory::submit! {
    Kind { tag: "parallel", role: "architecture", summary: "engine + motor on one shaft, clutch, stepped gearbox (Honda IMA); shaft speed from the gear" }
}
inventory::submit! {
    Kind { tag: "cvt", role: "architecture", summary: "engine + motor on one shaft into a CVT; engine speed on its optimal operating line within the ratio range" }
}
