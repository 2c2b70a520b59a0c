//! §5.6: the traction energy of the Civic; the car, cycles and model are those of
//! `studies/thesis/traction.json`.

experiment!(40, "traction", traction, "Traction energy of the Civic (§5.6)");

use super::{backward, cycle, toggles, Ctx};
use crate::row::{Row, Section};

/// `studies/thesis/traction.json`: the car and cycles of the traction energy.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Traction {
    /// The preset.
    pub(super) vehicle: String,
    /// The model it is driven under.
    pub(super) model: String,
    /// The cycles, and those of `--quick`.
    pub(super) cycles: Vec<String>,
    pub(super) quick_cycles: Vec<String>,
}

/// §5.6: the drive energy of the Civic on each cycle, by the thesis's convention and at the
/// wheels.
pub fn traction(ctx: &Ctx<'_>, plan: &Traction) -> Result<Section, String> {
    let mut s = Section { what: "Energy at the wheels of the Civic (with lumped rotating inertia), and the thesis's drive-power convention: positive = wheel energy + 300 W auxiliaries over the cycle, negative = the 60 % BER share of the braking energy.".into(), ..Section::default() };
    let car = ctx.car(&plan.vehicle)?;
    let t = toggles(&plan.model)?;
    for name in ctx.pick(&plan.cycles, &plan.quick_cycles) {
        let (r, _) = backward(&car, &cycle(name)?, &t)?;
        let kj = |what: &str, quantity: &str, v: f64| {
            Row::other(format!("traction/{name}/{what}"), quantity, "kJ", v)
        };
        s.rows
            .push(kj("positive", "drive energy", r.drive_energy_kj.positive));
        // The thesis's convention on a car that may have no battery: the body's BER share
        // of the braking energy, whether or not this car recovers it.
        let share = car.body().ber_fraction * r.traction_energy_kj.negative;
        s.rows.push(kj("negative", "drive energy", share));
        let wheel = &r.traction_energy_kj;
        s.rows
            .push(kj("wheel_positive", "wheel energy", wheel.positive));
        s.rows
            .push(kj("wheel_negative", "wheel energy", wheel.negative));
    }
    s.notes.push("On FTP-75 the negative part does not match the thesis (ours about −1670 kJ against −990 kJ); we have not found the convention that gives the thesis's figure.".into());
    Ok(s)
}
