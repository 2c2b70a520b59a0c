//! Table 3.2: engine downsizing, the Civic with a 1.6 l engine; the car, cycle and model are
//! those of `studies/thesis/3.2.json`.

experiment!(20, "3.2", conventional_32, "Engine downsizing: Civic 1.6 (table 3.2)");

use super::shared::{all_cars, Cars};
use super::Ctx;
use crate::row::Section;

/// Table 3.2: engine downsizing, the Civic with a 1.6 l engine.
pub fn conventional_32(ctx: &Ctx<'_>, plan: &Cars) -> Result<Section, String> {
    let mut s = Section { what: "The Civic with its engine scaled to 1.6 l at equal mean effective pressures (WOT torque, friction and pumping scale with displacement).".into(), ..Section::default() };
    all_cars(ctx, plan, &mut s)?;
    Ok(s)
}
