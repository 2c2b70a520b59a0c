//! Conventional cars (tables 3.1, 3.2, G.1) and the traction energy; the cars, cycles and
//! models are those of `studies/thesis/{3.1,3.2,G.1,traction}.json`.

use super::{cycle, toggles, Ctx};
use crate::row::{Row, Section};
use api::trajectory::trajectory_csv;

/// `studies/thesis/{3.1,3.2,G.1}.json`: conventional cars driven backwards on a cycle.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cars {
    /// The cycle; its phases `ece` and `eudc` give the city and highway figures.
    pub(super) cycle: String,
    /// The model (VII: no idle stop, no brake energy recovery, no charging).
    pub(super) model: String,
    /// The cars, in report order.
    pub(super) cars: Vec<Car>,
}

/// One car of [`Cars`].
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Car {
    /// The prefix of its rows (`3.1/jazz_mt`: `…/city`, `…/highway`, `…/combined`).
    pub(super) id: String,
    /// Its preset.
    pub(super) vehicle: String,
    /// The same car with a measured CVT map instead of the assumed losses (G.1).
    #[serde(default)]
    pub(super) measured: Option<Measured>,
}

/// The measured-map twin of a [`Car`].
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Measured {
    /// The prefix of its rows (`G.1m/jazz_cvt`).
    pub(super) id: String,
    /// Its preset.
    pub(super) vehicle: String,
    /// The car's name in the note that compares the two (`Jazz`).
    pub(super) name: String,
}

/// City, highway and combined fuel of one car on `plan`'s cycle, with its per-step CSV.
fn conventional(
    ctx: &Ctx<'_>,
    plan: &Cars,
    ids: &str,
    vehicle: &str,
    sec: &mut Section,
) -> Result<(), String> {
    let car = ctx.car(vehicle)?;
    let cyc = cycle(&plan.cycle)?;
    let t = toggles(&plan.model)?;
    let (r, points) =
        drivetrain::simulate_conventional(&car, &cyc, &t).map_err(|e| e.to_string())?;
    let city = r.phases.get("ece").map_or(f64::NAN, |p| p.fuel_l_per_100km);
    let highway = r
        .phases
        .get("eudc")
        .map_or(f64::NAN, |p| p.fuel_l_per_100km);
    sec.rows.push(Row::fuel(format!("{ids}/city"), city));
    sec.rows.push(Row::fuel(format!("{ids}/highway"), highway));
    sec.rows
        .push(Row::fuel(format!("{ids}/combined"), r.fuel_l_per_100km));
    let soc = vec![f64::NAN; points.len() + 1];
    let prepared = car.prepare_cycle(&cyc).map_err(|e| e.to_string())?;
    sec.csv.push((
        format!("{}.csv", ids.replace('/', "_")),
        trajectory_csv(&prepared, &points, &soc),
    ));
    Ok(())
}

/// Every car of `plan`, then every measured twin.
fn all_cars(ctx: &Ctx<'_>, plan: &Cars, s: &mut Section) -> Result<(), String> {
    for c in &plan.cars {
        conventional(ctx, plan, &c.id, &c.vehicle, s)?;
    }
    for m in plan.cars.iter().filter_map(|c| c.measured.as_ref()) {
        conventional(ctx, plan, &m.id, &m.vehicle, s)?;
    }
    Ok(())
}

/// Table 3.1: the conventional Jazz and Civic 1.3 with the manual gearbox.
pub fn conventional_31(ctx: &Ctx<'_>, plan: &Cars) -> Result<Section, String> {
    let mut s = Section { what: "Backward simulation of NEDC with the prescribed gears (one lower where the engine cannot deliver), all losses, 300 W auxiliaries on the crank, engine idling at standstill. City = the four ECE-15 cycles, highway = EUDC.".into(), ..Section::default() };
    all_cars(ctx, plan, &mut s)?;
    s.notes.push("The Willans engine model was calibrated once, on the Jazz MT, together with the thesis's idle fuel (0.076 g/s), sweet spot (32 %) and OOL fuel at 10 kW (0.737 g/s); the other vehicles use it untuned.".into());
    s.notes.push("The Civic runs Appendix D's final drive of 3.0, much taller than the Jazz's 4.111; with 4.111 the same Civic gives 7.26 / 5.01 / 5.84 l/100 km (`uncertainty/3.1/civic_1.3/…/final_drive/4.111`, measured in the uncertainty section), close to the thesis, which suggests the thesis's Civic model had a shorter final drive.".into());
    s.notes.push("The thesis's combined 5.6 for the Jazz is not the distance-weighted mean of its own 7.0 and 5.0 (5.74).".into());
    Ok(s)
}

/// Table 3.2: engine downsizing, the Civic with a 1.6 l engine.
pub fn conventional_32(ctx: &Ctx<'_>, plan: &Cars) -> Result<Section, String> {
    let mut s = Section { what: "The Civic with its engine scaled to 1.6 l at equal mean effective pressures (WOT torque, friction and pumping scale with displacement).".into(), ..Section::default() };
    all_cars(ctx, plan, &mut s)?;
    Ok(s)
}

/// Table G.1: the conventional cars with the CVT, and with a measured CVT map.
pub fn conventional_g1(ctx: &Ctx<'_>, plan: &Cars) -> Result<Section, String> {
    let mut s = Section { what: "Conventional Jazz and Civic with the CVT, engine speed on its optimal operating line within the ratio range (Appendix G).".into(), ..Section::default() };
    // The measured twins: the same cars with a measured map (ADVISOR's Subaru Justy ECVT)
    // for the assumed losses.
    all_cars(ctx, plan, &mut s)?;
    s.notes.push("The thesis's CVT efficiency map (figure G.5) was lost; our loss-torque coefficients (pump 2 N·m + 0.004 N·m/(rad/s), 3 % mechanical) are assumptions, and OOL tracking is idealised (no ratio-change dynamics).".into());
    let ours = |id: &str| {
        s.rows
            .iter()
            .find(|r| r.id == id)
            .map_or(f64::NAN, |r| r.ours)
    };
    let changes: Vec<String> = plan
        .cars
        .iter()
        .filter_map(|c| c.measured.as_ref().map(|m| (c, m)))
        .map(|(c, m)| {
            let (with, without) = (
                ours(&format!("{}/combined", m.id)),
                ours(&format!("{}/combined", c.id)),
            );
            format!("{:+.1} % ({})", (with / without - 1.0) * 100.0, m.name)
        })
        .collect();
    s.notes.push(format!("The measured map changes the combined figures by {}: the lost map does not explain G.1's gap to the thesis.", changes.join(" and ")));
    s.notes.push("`G.1m/…`: the same cars with the measured efficiency map of the Subaru Justy ECVT (ADVISOR's TX_CVT50_SUBARU, University of Maryland test data; `vehicles/*_cvt_measured.json`) instead of the assumed loss coefficients, with the cars' own ratio range and final drive; the map includes the final drive's losses. Its data cover pulley ratios 0.5–2.5, 1500–5000 rpm and 13.6–95 N·m; below 0.5 and 1500 rpm the nearest map holds.".into());
    Ok(s)
}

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
        let (r, _) = drivetrain::simulate_conventional(&car, &cycle(name)?, &t)
            .map_err(|e| e.to_string())?;
        let kj = |what: &str, quantity: &str, v: f64| {
            Row::other(format!("traction/{name}/{what}"), quantity, "kJ", v)
        };
        s.rows
            .push(kj("positive", "drive energy", r.drive_energy_kj.positive));
        s.rows
            .push(kj("negative", "drive energy", r.drive_energy_kj.negative));
        let wheel = &r.traction_energy_kj;
        s.rows
            .push(kj("wheel_positive", "wheel energy", wheel.positive));
        s.rows
            .push(kj("wheel_negative", "wheel energy", wheel.negative));
    }
    s.notes.push("On FTP-75 the negative part does not match the thesis (ours about −1670 kJ against −990 kJ); we have not found the convention that gives the thesis's figure.".into());
    Ok(s)
}
