//! Conventional cars (tables 3.1, 3.2, G.1) and the traction energy.

use super::cycle;
use super::Ctx;
use crate::row::{Row, Section};
use api::trajectory::trajectory_csv;
use drivetrain::Toggles;

fn conventional(
    ctx: &Ctx<'_>,
    ids: &str,
    vehicle: &str,
    thesis: [f64; 3],
    sec: &mut Section,
) -> Result<(), String> {
    let car = ctx.car(vehicle)?;
    let nedc = cycle("nedc")?;
    let t = Toggles::CONVENTIONAL;
    let (r, points) =
        drivetrain::simulate_conventional(&car, &nedc, &t).map_err(|e| e.to_string())?;
    let city = r.phases.get("ece").map_or(f64::NAN, |p| p.fuel_l_per_100km);
    let highway = r
        .phases
        .get("eudc")
        .map_or(f64::NAN, |p| p.fuel_l_per_100km);
    sec.rows
        .push(Row::fuel(format!("{ids}/city"), city, Some(thesis[0])));
    sec.rows.push(Row::fuel(
        format!("{ids}/highway"),
        highway,
        Some(thesis[1]),
    ));
    sec.rows.push(Row::fuel(
        format!("{ids}/combined"),
        r.fuel_l_per_100km,
        Some(thesis[2]),
    ));
    let soc = vec![f64::NAN; points.len() + 1];
    let prepared = car.prepare_cycle(&nedc).map_err(|e| e.to_string())?;
    sec.csv.push((
        format!("{}.csv", ids.replace('/', "_")),
        trajectory_csv(&prepared, &points, &soc),
    ));
    Ok(())
}

pub fn conventional_31(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: "Backward simulation of NEDC with the prescribed gears (one lower where the engine cannot deliver), all losses, 300 W auxiliaries on the crank, engine idling at standstill. City = the four ECE-15 cycles, highway = EUDC.".into(), ..Section::default() };
    conventional(ctx, "3.1/jazz_mt", "jazz_1.4_mt", [7.0, 5.0, 5.6], &mut s)?;
    conventional(
        ctx,
        "3.1/civic_1.3",
        "civic_1.3_conventional",
        [7.1, 5.1, 5.8],
        &mut s,
    )?;
    s.notes.push("The Willans engine model was calibrated once, on the Jazz MT, together with the thesis's idle fuel (0.076 g/s), sweet spot (32 %) and OOL fuel at 10 kW (0.737 g/s); the other vehicles use it untuned.".into());
    s.notes.push("The Civic runs Appendix D's final drive of 3.0, much taller than the Jazz's 4.111; with 4.111 the same Civic gives 7.26 / 5.01 / 5.84 l/100 km (`uncertainty/3.1/civic_1.3/…/final_drive/4.111`, measured in the uncertainty section), close to the thesis, which suggests the thesis's Civic model had a shorter final drive.".into());
    s.notes.push("The thesis's combined 5.6 for the Jazz is not the distance-weighted mean of its own 7.0 and 5.0 (5.74).".into());
    Ok(s)
}

pub fn conventional_32(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: "The Civic with its engine scaled to 1.6 l at equal mean effective pressures (WOT torque, friction and pumping scale with displacement).".into(), ..Section::default() };
    conventional(
        ctx,
        "3.2/civic_1.6",
        "civic_1.6_conventional",
        [8.4, 5.4, 6.5],
        &mut s,
    )?;
    Ok(s)
}

pub fn conventional_g1(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: "Conventional Jazz and Civic with the CVT, engine speed on its optimal operating line within the ratio range (Appendix G).".into(), ..Section::default() };
    conventional(
        ctx,
        "G.1/jazz_cvt",
        "jazz_1.4_cvt",
        [6.46, 4.72, 5.38],
        &mut s,
    )?;
    conventional(
        ctx,
        "G.1/ima_cvt",
        "civic_cvt_conventional",
        [6.69, 4.92, 5.59],
        &mut s,
    )?;
    // The same cars with a measured map (ADVISOR's Subaru Justy ECVT) for the assumed losses.
    conventional(
        ctx,
        "G.1m/jazz_cvt",
        "jazz_1.4_cvt_measured",
        [6.46, 4.72, 5.38],
        &mut s,
    )?;
    conventional(
        ctx,
        "G.1m/ima_cvt",
        "civic_cvt_conventional_measured",
        [6.69, 4.92, 5.59],
        &mut s,
    )?;
    s.notes.push("The thesis's CVT efficiency map (figure G.5) was lost; our loss-torque coefficients (pump 2 N·m + 0.004 N·m/(rad/s), 3 % mechanical) are assumptions, and OOL tracking is idealised (no ratio-change dynamics).".into());
    let ours = |id: &str| {
        s.rows
            .iter()
            .find(|r| r.id == id)
            .map_or(f64::NAN, |r| r.ours)
    };
    let change = |car: &str| {
        let (m, a) = (
            ours(&format!("G.1m/{car}/combined")),
            ours(&format!("G.1/{car}/combined")),
        );
        (m / a - 1.0) * 100.0
    };
    s.notes.push(format!("The measured map changes the combined figures by {:+.1} % (Jazz) and {:+.1} % (Civic): the lost map does not explain G.1's gap to the thesis.", change("jazz_cvt"), change("ima_cvt")));
    s.notes.push("`G.1m/…`: the same cars with the measured efficiency map of the Subaru Justy ECVT (ADVISOR's TX_CVT50_SUBARU, University of Maryland test data; `vehicles/*_cvt_measured.json`) instead of the assumed loss coefficients, with the cars' own ratio range and final drive; the map includes the final drive's losses. Its data cover pulley ratios 0.5–2.5, 1500–5000 rpm and 13.6–95 N·m; below 0.5 and 1500 rpm the nearest map holds.".into());
    Ok(s)
}

pub fn traction(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: "Energy at the wheels of the Civic (with lumped rotating inertia), and the thesis's drive-power convention: positive = wheel energy + 300 W auxiliaries over the cycle, negative = the 60 % BER share of the braking energy.".into(), ..Section::default() };
    let car = ctx.car("civic_1.3_conventional")?;
    let t = Toggles::CONVENTIONAL;
    let mut cycles_run = vec![("nedc", 3990.0, -720.0)];
    if !ctx.quick {
        cycles_run.push(("ftp75", 6750.0, -990.0));
    }
    for (name, pos, neg) in cycles_run {
        let (r, _) = drivetrain::simulate_conventional(&car, &cycle(name)?, &t)
            .map_err(|e| e.to_string())?;
        s.rows.push(Row::other(
            format!("traction/{name}/positive"),
            "drive energy",
            "kJ",
            r.drive_energy_kj.positive,
            Some(pos),
        ));
        s.rows.push(Row::other(
            format!("traction/{name}/negative"),
            "drive energy",
            "kJ",
            r.drive_energy_kj.negative,
            Some(neg),
        ));
        s.rows.push(Row::other(
            format!("traction/{name}/wheel_positive"),
            "wheel energy",
            "kJ",
            r.traction_energy_kj.positive,
            None,
        ));
        s.rows.push(Row::other(
            format!("traction/{name}/wheel_negative"),
            "wheel energy",
            "kJ",
            r.traction_energy_kj.negative,
            None,
        ));
    }
    s.notes.push("On FTP-75 the negative part does not match the thesis (ours about −1670 kJ against −990 kJ); we have not found the convention that gives the thesis's figure.".into());
    Ok(s)
}
