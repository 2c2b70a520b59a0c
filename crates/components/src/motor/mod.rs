//! The motor role: the serialized trait and the loss map the power-flow code uses.

mod limits;
mod loss_model;
mod map;
mod power_efficiency;
mod tabulated;

pub use loss_model::LossModelMotor;
pub use map::{MotorAtSpeed, MotorLimit, MotorMap};
pub use power_efficiency::PowerEfficiencyMotor;
pub use tabulated::TabulatedMotor;

use crate::error::FieldError;
use crate::scale::{Scale, Scaled};

/// An electric machine incl. its power electronics, as written in a vehicle file.
///
/// Each kind produces a [`MotorMap`]: loss power over speed × torque plus torque limits.
/// Electrical power is `T·ω + P_loss(ω, T)` in both directions, so motoring draws more than
/// it gives and generating returns less than it takes.
#[typetag::serde(tag = "type")]
pub trait Motor: Send + Sync + std::fmt::Debug {
    /// Checks the data; paths in the error are relative to the component.
    fn validate(&self) -> Result<(), FieldError>;
    /// The tabulated form, after validation.
    fn map(&self) -> Result<MotorMap, FieldError>;
    /// DC voltage the machine is rated for (to match against the battery).
    fn rated_voltage_v(&self) -> f64;
    /// The same machine scaled (`rated_power_w` by torque scaling); kinds that cannot be
    /// scaled refuse. Paths in the error are relative to the component.
    fn scaled(&self, scale: &Scale) -> Result<Scaled<Box<dyn Motor>>, FieldError> {
        Err(scale.refused(self.typetag_name()))
    }
}
