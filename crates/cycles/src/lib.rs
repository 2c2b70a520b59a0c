//! Drive cycles for the hybrid energy-management study: the NEDC generated from its
//! regulation, the EPA's UDDS, FTP-75 and HWFET, user traces from CSV or JSON, and a gear
//! schedule for traces that prescribe no gears.
//!
//! Every cycle is a speed trace sampled each second; its steps are the 1 s intervals
//! between samples, each with mean speed, acceleration, grade and (optionally) a gear.
//!
//! ```
//! let nedc = cycles::by_name("nedc")?;
//! assert_eq!(nedc.n_steps(), 1180);
//! let city = nedc.slice(nedc.phase("ece").expect("the NEDC has an ece phase"));
//! assert!((city.distance_m() - 4073.0).abs() < 1.0);
//! // A trace without gears gets them from a shift schedule.
//! let udds = cycles::resolve("udds")?.with_gears(&cycles::GearSchedule::default());
//! assert_eq!(udds.traction_gear(0), None); // standing still
//! # Ok::<(), cycles::CycleError>(())
//! ```

mod builtin;
mod columns;
mod cycle;
mod error;
mod load;
mod nedc;
mod schedule;
mod table;

pub use builtin::{
    builtin_names, builtin_summaries, by_name, format_summaries, ftp75_with, ftp75_with_soak,
    resolve, FtpOptions, FTP_SOAK_S,
};
pub use columns::SpeedUnit;
pub use cycle::{Cycle, CycleSummary, Phase, Step, STANDSTILL_M_S};
pub use error::{CycleError, Location, Place};
pub use load::{load, load_str, read_capped, LoadOptions, MAX_DURATION_S, MAX_FILE_BYTES};
pub use nedc::{nedc, ECE15_STEPS};
pub use schedule::GearSchedule;
