//! The drivetrain: a vehicle assembled from its JSON description, and the backward,
//! quasi-static power flow from a drive cycle to the operating point of every component.
//!
//! The one query that the optimiser and the rule-based controllers share is
//! [`Powertrain::evaluate`]: a step's [`Demand`] and a battery internal power in, the whole
//! [`OperatingPoint`] (or the [`Infeasible`] limit) out. Which losses and modes count is data
//! ([`Toggles`]), so each of the thesis's models I–XI is one value.
//!
//! ```
//! use drivetrain::{Powertrain, Toggles, VehicleFile};
//! let car = Powertrain::assemble(VehicleFile::resolve("civic_ima_mt").unwrap()).unwrap();
//! let nedc = cycles::by_name("nedc").unwrap();
//! let t = Toggles::model("V").unwrap();
//! let step = nedc.step(30); // steady 15 km/h in first gear
//! let d = car.demand(&step, car.engaged(&nedc, 30), &t).unwrap();
//! let p = car.evaluate(&d, 0.0, true, &t).unwrap();
//! assert!(p.fuel_g_s > 0.0);
//! ```
//!
//! Reference: L. Guzzella, A. Sciarretta, *Vehicle Propulsion Systems*, ch. 2–4 (backward
//! quasi-static simulation); the thesis, chapters 2–3 and Appendix G.

mod architecture;
mod body;
mod csv;
mod demand;
mod error;
mod gears;
mod model;
mod point;
mod powertrain;
mod simulate;
mod validate;
mod vehicle;

pub use architecture::{Architecture, CvtOol, Parallel, SpeedPolicy};
pub use body::Body;
pub use csv::{trajectory_row, TRAJECTORY_HEADER};
pub use demand::{ClutchState, Demand};
pub use error::{Infeasible, StepError};
pub use gears::{PointError, CVT_ITERATIONS};
pub use model::{Toggles, UnloadedEngine};
pub use point::{Mode, OperatingPoint, MODE_ZERO_W};
pub use powertrain::Powertrain;
pub use simulate::{
    simulate_conventional, summarize, PhaseResult, SimError, SimResult, TractionEnergy,
};
pub use validate::validate_json;
pub use vehicle::{parse_json, LoadError, VehicleFile, PRESETS};
