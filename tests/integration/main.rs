//! Integration tests across crates: the DP optimum of the Civic IMA and its invariants.

mod appendix_f;
mod best_effort;
mod conventional;
mod dp_problem;
mod dp_reevaluated;
mod ecvt;
mod gearboxes;
mod kinds;
mod power_split;
mod trends;
mod weak_battery;
