//! Design sweeps: a vehicle's JSON varied along axes (a value set or scaled at a JSON path,
//! a motor re-rated, a battery of more modules), every design driven over cycles by DP or a
//! controller, on all cores, sharded for a cluster, resumable, merged.
//!
//! ```json
//! {
//!   "name": "ima_sizing",
//!   "vehicle": "civic_ima_mt",
//!   "axes": [
//!     {"name": "motor_rated_w", "path": "/motor", "op": "motor_power",
//!      "range": {"from": 5000, "to": 30000, "step": 5000}, "added_mass_kg_per_unit": 0.006},
//!     {"name": "modules", "path": "/battery", "op": "battery_modules", "base_modules": 20,
//!      "values": [10, 20, 40], "added_mass_kg_per_unit": 1.445}
//!   ],
//!   "cycles": ["nedc"],
//!   "methods": [{"type": "dp", "model": "V", "grid_j": 500}]
//! }
//! ```
//!
//! Every axis value is applied alone to the base vehicle and its parts checked by the normal
//! loader before anything runs, so a bad path or value is an error naming the axis; whether
//! the parts of a design fit together (a battery that can feed the motor) is that design's
//! outcome, a row of status `invalid` with the loader's reason. Designs are
//! numbered in grid order (the last axis fastest) or list order; shard K of N takes the
//! designs `i` with `i mod N = K − 1`.

mod axis;
mod error;
mod exec;
mod file;
mod method;
mod pareto;
mod run;
pub mod scale;
mod setup;
pub mod slurm;
pub mod store;
pub mod table;

pub use axis::MAX_AXIS_VALUES;
pub use error::SweepError;
pub use exec::{merge, run, run_until, settings, unusable_note, Merged, Outcome};
pub use file::{Axis, ControllerMethod, DpMethod, Method, Op, Range, SweepFile};
pub use method::{Plan, Source};
pub use pareto::pareto_front;
pub use run::{DesignResult, Limits, Row, Status};
pub use setup::{assemble, CyclePlan, Designs, Sweep, MAX_DESIGNS};
pub use store::{PlainWriter, Shard, Writer};
