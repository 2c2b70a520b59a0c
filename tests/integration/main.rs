//! Integration tests across crates: the DP optimum of the Civic IMA and its invariants.

mod dp_problem;
mod kinds;
mod trends;
