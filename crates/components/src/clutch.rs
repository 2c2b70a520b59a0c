//! The clutch role: when it is open, when it slips, and what slipping costs (thesis eq. 2.6).

use crate::error::{check, FieldError};
use crate::registry::Kind;
use serde::{Deserialize, Serialize};

/// A launch clutch between the gearbox and the wheels.
#[typetag::serde(tag = "type")]
pub trait Clutch: Send + Sync + std::fmt::Debug {
    /// Checks the data; paths in the error are relative to the component.
    fn validate(&self) -> Result<(), FieldError>;
    /// Wheel speed from which the clutch can be closed.
    fn engage_wheel_speed_rad_s(&self) -> f64;
    /// Power lost slipping: `(ω_in − ω_out)·T`, with `ω_in` the speed the input is held at.
    fn slip_loss_w(&self, input_speed_rad_s: f64, output_speed_rad_s: f64, torque_nm: f64) -> f64 {
        ((input_speed_rad_s - output_speed_rad_s) * torque_nm).max(0.0)
    }
}

/// A dry friction clutch: open at standstill, slipping below its engagement speed.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionClutch {
    /// Wheel speed at which the clutch closes (thesis: 6.02 rad/s).
    pub engage_wheel_speed_rad_s: f64,
}

#[typetag::serde(name = "friction_clutch")]
impl Clutch for FrictionClutch {
    fn validate(&self) -> Result<(), FieldError> {
        check::non_negative("engage_wheel_speed_rad_s", self.engage_wheel_speed_rad_s)
    }

    fn engage_wheel_speed_rad_s(&self) -> f64 {
        self.engage_wheel_speed_rad_s
    }
}

inventory::submit! {
    Kind { tag: "friction_clutch", role: "clutch", summary: "dry launch clutch: open at standstill, slips (loss = speed difference x torque) below its engagement wheel speed" }
}
