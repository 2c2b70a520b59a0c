//! The engine role: the serialized trait and the tabulated map the power-flow code uses.

mod map;
mod power_efficiency;
mod tabulated;
mod willans;

pub use map::{EngineAtSpeed, EngineLimit, EngineMap, FuelBasis, Ool, OolPoint};
pub use power_efficiency::PowerEfficiencyEngine;
pub use tabulated::{AboveWot, BelowMap, TabulatedEngine};
pub use willans::WillansEngine;

use crate::error::FieldError;
use crate::scale::{Scale, Scaled};

/// An internal-combustion engine, as written in a vehicle file.
///
/// Each kind checks its own data ([`Engine::validate`]) and produces the tabulated
/// [`EngineMap`] that the drivetrain's hot loops use, so no trait object is called per
/// operating point.
#[typetag::serde(tag = "type")]
pub trait Engine: Send + Sync + std::fmt::Debug {
    /// Checks the data; paths in the error are relative to the component.
    fn validate(&self) -> Result<(), FieldError>;
    /// The tabulated form (fuel map, WOT and drag curves), after validation.
    fn map(&self) -> Result<EngineMap, FieldError>;
    /// The same engine scaled (`displacement_l` at equal BMEP); kinds that cannot be scaled
    /// refuse. Paths in the error are relative to the component.
    fn scaled(&self, scale: &Scale) -> Result<Scaled<Box<dyn Engine>>, FieldError> {
        Err(scale.refused(self.typetag_name()))
    }
}
