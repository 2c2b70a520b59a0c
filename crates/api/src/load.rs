//! A vehicle assembled whole, with the plausibility warnings of its file and parts.

use components::plausible::Warning;
use drivetrain::{Powertrain, VehicleFile};

/// Assembles `v` (named `given` in messages, as the user gave it) and returns the car with
/// its warnings: the part references' first, then the car's.
pub fn assemble(v: VehicleFile, given: &str) -> Result<(Powertrain, Vec<Warning>), String> {
    let (ah, volts) = crate::warnings::facts(&v);
    let mut warnings = crate::warnings::parts(&v);
    let car = Powertrain::assemble(v).map_err(|e| format!("{given}: {e}"))?;
    warnings.extend(crate::warnings::car(&car, ah, volts));
    Ok((car, warnings))
}
