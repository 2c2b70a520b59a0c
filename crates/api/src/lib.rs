//! What the command line (`xtask`) and the Python package (`crates/python`) share, so both
//! give the same defaults, the same results and the same error messages: the options of each
//! command with their checks, loading a vehicle with its plausibility warnings, the last checks
//! on a result and the `settings` object every JSON result carries.
//!
//! Errors are the messages the CLI prints after `error: ` (plain `String`s): this crate is
//! the boundary where typed errors of the library crates become text for a person.

pub mod accelerate;
pub mod checks;
pub mod derive;
pub mod inputs;
pub mod load;
pub mod optimize;
pub mod schema;
pub mod settings;
pub mod simulate;
pub mod trajectory;
pub mod warnings;

pub use load::assemble;
pub use optimize::{ModeOptions, OptimizeOptions};
pub use simulate::{DeriveKind, DeriveOptions, SimulateOptions};
