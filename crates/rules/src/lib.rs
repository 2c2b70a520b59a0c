//! Rule-based energy management derived from the DP optimum (thesis chapter 6), simulated
//! forward with the battery's SOC.
//!
//! Controllers are registered, serializable kinds (role `"controller"`), so a user writes one
//! in JSON: [`PowerSplit`] (`power_split`, regions on drive power, thesis §6.1, the thesis's
//! table by default), [`TorqueSplit`] (`torque_split`, regions on gearbox-input torque,
//! §6.2), [`ChargeSustaining`] (`charge_sustaining`, the SOC guard of §6.1.2 around any
//! controller), [`Ecms`] and [`AEcms`] (`ecms`, `a_ecms`: equivalent consumption
//! minimisation, s from the DP costate by [`equivalence_from_dp`]) and [`HondaIma`]
//! (`honda_ima`, Honda's production strategy, thesis App. C); [`pmp()`] is Pontryagin's
//! principle offline. [`simulate`] drives one forward over a cycle and reports fuel raw and
//! SOC-corrected ([`charging_optimum`], fig. 6.4); [`derive()`] reads the regions and laws off
//! a DP optimum and refines them by a derivative-free search on the training cycle.
//! The engine-off variant of §6.3 is the model toggle `engine_off_unloaded`: controllers
//! then switch the engine off in motor-only and braking modes.
//!
//! ```no_run
//! use drivetrain::{Powertrain, Toggles, VehicleFile};
//! let car = Powertrain::assemble(VehicleFile::resolve("civic_ima_mt").unwrap()).unwrap();
//! let nedc = cycles::by_name("nedc").unwrap();
//! let t = Toggles::model("V").unwrap();
//! let mut ps = rules::PowerSplit::default();
//! let run = rules::simulate(&car, &nedc, &mut ps, &t, &rules::SimOptions::default()).unwrap();
//! println!("power split: {:.2} l/100 km, {:.2} SOC-corrected", run.fuel_l_per_100km, run.fuel_corrected_l_per_100km);
//!
//! let spec = problem::Spec { toggles: t, grid_j: 100.0, ..problem::Spec::default() };
//! let dp = problem::optimize_named(&car, &nedc, &spec, "V").unwrap();
//! let derived = rules::derive(&car, &nedc, &dp, rules::RuleKind::TorqueSplit, &t, &Default::default()).unwrap();
//! println!("{}", derived.report);
//! let json = serde_json::to_string_pretty(&derived.controller).unwrap(); // rules.json
//! # let _ = json;
//! ```
//!
//! Reference: the thesis, chapter 6 (rule-based controller) and §5.5–5.6.

mod compare;
mod context;
mod controller;
mod correction;
mod csv;
mod derive;
mod drive;
mod ecms;
mod error;
mod fallback;
mod honda;
mod horizon;
mod horizon_plan;
mod kinetic;
mod pmp;
mod power_split;
mod refine;
mod regions;
mod resolve;
mod segment;
mod simulate;
mod size;
mod sustain;
mod ths;
mod torque_split;

pub use compare::{dp_energy_price, dp_fuel_at_end_soc, dp_fuel_by_end_soc, DpEndFuel};
pub use context::{Context, Decision};
pub use controller::{Controller, LayoutFacts};
pub use correction::{
    charging_curve, charging_optimum, charging_optimum_exhaustive, soc_correction_g, ChargePoint,
};
pub use csv::{trajectory_csv, TrajectoryCsv};
pub use derive::{derive, DeriveOptions, Derived, Fit, Price, RuleKind};
pub use drive::{simulate_streamed, steps_driven, RunStart, StepRecord};
pub use ecms::{equivalence_from_dp, AEcms, Ecms, CANDIDATES, COSTATE_DELTA_SOC};
pub use error::RulesError;
pub use fallback::Fallback;
pub use honda::HondaIma;
pub use horizon::{HorizonDp, HorizonGridRun, HorizonTrace};
pub use kinetic::Recovery;
pub use pmp::{pmp, PmpRun, PmpSwitch};
pub use power_split::PowerSplit;
pub use regions::{Axis, Region, RegionMode};
pub use resolve::{controller_by_name_or_path, controller_from_json, CONTROLLER_NAMES};
pub use segment::{Bin, THESIS_STRUCTURE};
pub use simulate::{simulate, Prepared, RuleRun, SimOptions, StepNote};
pub use size::{pmp_size, streamed_size, RunSize};
pub use sustain::ChargeSustaining;
pub use ths::Ths;
pub use torque_split::TorqueSplit;
