//! Table 3.1: the conventional Jazz and Civic 1.3 with the manual gearbox; the cars, cycle and
//! model are those of `studies/thesis/3.1.json`.

experiment!(10, "3.1", conventional_31, "Conventional Jazz and Civic 1.3, manual (table 3.1)");

use super::shared::{all_cars, Cars};
use super::Ctx;
use crate::row::Section;

/// Table 3.1: the conventional Jazz and Civic 1.3 with the manual gearbox.
pub fn conventional_31(ctx: &Ctx<'_>, plan: &Cars) -> Result<Section, String> {
    let mut s = Section { what: "Backward simulation of NEDC with the prescribed gears (one lower where the engine cannot deliver), all losses, 300 W auxiliaries on the crank, engine idling at standstill. City = the four ECE-15 cycles, highway = EUDC.".into(), ..Section::default() };
    all_cars(ctx, plan, &mut s)?;
    s.notes.push("The Willans engine model was calibrated once, on the Jazz MT, together with the thesis's idle fuel (0.076 g/s), sweet spot (32 %) and OOL fuel at 10 kW (0.737 g/s); the other vehicles use it untuned.".into());
    s.notes.push("The Civic runs Appendix D's final drive of 3.0, much taller than the Jazz's 4.111; with 4.111 the same Civic gives 7.26 / 5.01 / 5.84 l/100 km (`uncertainty/3.1/civic_1.3/…/final_drive/4.111`, measured in the uncertainty section), close to the thesis, which suggests the thesis's Civic model had a shorter final drive.".into());
    s.notes.push("The thesis's combined 5.6 for the Jazz is not the distance-weighted mean of its own 7.0 and 5.0 (5.74).".into());
    Ok(s)
}
