//! DP of the hybrid: grid, models I–XI, η_s, engine off, CVT (tables 5.4–5.6, fig. 5.7, 6.3, G.2, G.3).

use super::Ctx;
use super::{cycle, dp, toggles};
use crate::figures::Series;
use crate::plots;
use crate::row::{Row, Section};
use api::trajectory::trajectory_csv;
use drivetrain::Toggles;

pub fn grid_54(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: "Model I (basic) on NEDC at three grid steps; the 1000 and 500 J grids are subsets of the 100 J grid, so the optimum can only fall as the grid is refined.".into(), ..Section::default() };
    let car = ctx.car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    for (g, th) in [(1000.0, 4.02), (500.0, 3.94), (100.0, 3.86)] {
        let r = dp(&car, &nedc, toggles("I")?, g, "I")?;
        s.rows.push(Row::fuel(
            format!("5.4/I/{g:.0}J"),
            r.result.fuel_l_per_100km,
            Some(th),
        ));
    }
    Ok(s)
}

pub fn components_55(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: format!("DP optimum on NEDC, prescribed gears, {} J grid, for the thesis's models adding one loss at a time.", ctx.grid_j), ..Section::default() };
    let car = ctx.car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    let models = [
        ("I", 3.86),
        ("II", 4.06),
        ("III", 4.12),
        ("IV", 4.23),
        ("IV+drag", 4.34),
        ("IV+drag+aux", 4.45),
        ("V", 4.57),
    ];
    for (m, th) in models {
        let r = dp(&car, &nedc, toggles(m)?, ctx.grid_j, m)?;
        s.rows.push(Row::fuel(
            format!("5.5/{m}"),
            r.result.fuel_l_per_100km,
            Some(th),
        ));
        let file = format!("power_split_{}.svg", m.replace('+', "_"));
        plots::power_split(
            ctx.figures_dir,
            &file,
            &format!("Power split, model {m} (DP, NEDC)"),
            &r.points,
        )?;
        s.figures.push((file, format!("Power split of the DP optimum, model {m}: engine and motor power against the drive power at the gearbox input")));
        s.csv.push((
            format!("dp_nedc_model_{}.csv", m.replace('+', "_")),
            trajectory_csv(&r.problem.cycle, &r.points, &r.soc),
        ));
        if m == "II" || m == "III" || m == "IV" {
            s.rows.push(Row::other(
                format!("5.5/{m}/mean_battery_efficiency"),
                "mean battery efficiency",
                "-",
                r.result.mean_battery_efficiency,
                Some(if m == "III" { 1.0 } else { 0.95 }),
            ));
            s.rows.push(Row::other(
                format!("5.5/{m}/mean_motor_efficiency"),
                "mean motor efficiency",
                "-",
                r.result.mean_motor_efficiency,
                Some(if m == "II" { 1.0 } else { 0.89 }),
            ));
        }
        if m == "V" {
            plots::torque_split(
                ctx.figures_dir,
                "torque_split_V.svg",
                "Torque split, model V (DP, NEDC)",
                &r.points,
            )?;
            s.figures.push(("torque_split_V.svg".into(), "Torque split of the model-V optimum: engine and motor torque against the drive torque at the gearbox input".into()));
            plots::soc(
                ctx.figures_dir,
                "soc_V.svg",
                "SOC of the model-V optimum on NEDC",
                &[("DP model V", &r.soc)],
            )?;
            s.figures.push((
                "soc_V.svg".into(),
                "Battery SOC along the model-V optimum".into(),
            ));
            plots::engine_map(
                ctx.figures_dir,
                "engine_map_V.svg",
                "Engine operating points, model V",
                &car,
                &r.points,
            )?;
            s.figures.push(("engine_map_V.svg".into(), "Engine operating points of the model-V optimum over the BSFC map, with WOT and OOL".into()));
            plots::motor_map(
                ctx.figures_dir,
                "motor_map_V.svg",
                "Motor operating points, model V",
                &car,
                &r.points,
            )?;
            s.figures.push((
                "motor_map_V.svg".into(),
                "Motor operating points of the model-V optimum over its efficiency map".into(),
            ));
            s.rows.push(Row::other(
                "5.5/V/mean_battery_efficiency",
                "mean battery efficiency",
                "-",
                r.result.mean_battery_efficiency,
                Some(0.95),
            ));
            s.rows.push(Row::other(
                "5.5/V/mean_motor_efficiency",
                "mean motor efficiency",
                "-",
                r.result.mean_motor_efficiency,
                Some(0.89),
            ));
        }
    }
    s.notes.push("The thesis does not say what separates \"IV + drag + auxiliaries\" (4.45) from V (4.57); we read it as the clutch's launch losses, on in V only.".into());
    s.notes.push("The motor is a loss model tuned to the thesis's mean efficiency (0.89), not ADVISOR's scaled map; the battery's resistances reproduce the thesis's ±10 kW ↔ −12.351/+8.736 kW.".into());
    s.notes.push(
        "Our mean battery efficiency counts discharge as P_batt/P_s so both directions are ≤ 1."
            .into(),
    );
    Ok(s)
}

pub fn eta_s_57(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: format!("Model VI: the basic model with a constant efficiency η_s of battery and motor together, swept from 0 to 1 ({} J grid).", ctx.grid_j), ..Section::default() };
    let car = ctx.car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    let mut pts = Vec::new();
    for i in 0..=8 {
        let eta = f64::from(i) * 0.125;
        let t = Toggles {
            constant_eta_s: Some(eta),
            ..toggles("VI")?
        };
        let r = dp(&car, &nedc, t, ctx.grid_j, "VI")?;
        s.rows.push(Row::fuel(
            format!("5.7/VI/eta={eta:.3}"),
            r.result.fuel_l_per_100km,
            None,
        ));
        pts.push((eta, r.result.fuel_l_per_100km));
    }
    let mut means = Vec::new();
    for m in ["II", "III", "IV"] {
        let r = dp(&car, &nedc, toggles(m)?, ctx.grid_j, m)?;
        let eta = r.result.mean_battery_efficiency * r.result.mean_motor_efficiency;
        s.rows.push(Row::other(
            format!("5.7/{m}/mean_eta_s"),
            "mean battery × motor efficiency",
            "-",
            eta,
            Some(match m {
                "II" => 0.95,
                "III" => 0.89,
                _ => 0.85,
            }),
        ));
        means.push((eta, r.result.fuel_l_per_100km));
    }
    plots::curve(
        ctx.figures_dir,
        "fuel_vs_eta_s.svg",
        "Fuel against the constant efficiency of battery + motor (model VI)",
        "η_s [-]",
        "fuel [l/100 km]",
        vec![
            Series::samples("model VI", pts),
            Series::dots("models II-IV at their mean η_s", means).labelled(vec![
                "II".into(),
                "III".into(),
                "IV".into(),
            ]),
        ],
    )?;
    s.figures.push(("fuel_vs_eta_s.svg".into(), "Fuel of the DP optimum against a constant η_s (line) and models II–IV at their mean efficiencies (dots), as the thesis's figure 5.7".into()));
    Ok(s)
}

pub fn modes_56(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: format!("The full IMA with idle stop, BER and charging switched on step by step (DP, NEDC, {} J grid); model V on FTP-75.", ctx.grid_j), ..Section::default() };
    let car = ctx.car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    for (m, th) in [
        ("VII", 5.72),
        ("VIII", 5.40),
        ("IX", 4.72),
        ("X", 5.24),
        ("XI", 4.57),
    ] {
        let r = dp(&car, &nedc, toggles(m)?, ctx.grid_j, m)?;
        s.rows.push(Row::fuel(
            format!("5.6/{m}"),
            r.result.fuel_l_per_100km,
            Some(th),
        ));
        if m == "VII" {
            s.rows
                .push(Row::fuel("5.2/VII", r.result.fuel_l_per_100km, Some(5.72)));
        }
    }
    if !ctx.quick {
        let r = dp(&car, &cycle("ftp75")?, toggles("V")?, ctx.grid_j, "V")?;
        s.rows
            .push(Row::fuel("5.6/ftp/V", r.result.fuel_l_per_100km, Some(4.8)));
        s.csv.push((
            "dp_ftp75_model_V.csv".into(),
            trajectory_csv(&r.problem.cycle, &r.points, &r.soc),
        ));
    }
    s.notes.push("Our auxiliaries draw on the battery, so idle stop alone (VIII: no BER, no CH) cannot hold the SOC and DP does not use it: VIII equals VII. The thesis counts idle stop as free (its saving equals idle fuel × idle time).".into());
    Ok(s)
}

pub fn engine_off_63(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: "Model V with the engine switched off, not idling, in motor-only and braking modes (the thesis's recommendation, §6.3), solved by DP.".into(), ..Section::default() };
    let car = ctx.car("civic_ima_mt")?;
    let t = Toggles {
        engine_off_unloaded: true,
        ..toggles("V")?
    };
    let r = dp(&car, &cycle("nedc")?, t, ctx.grid_j, "V, engine off")?;
    s.rows.push(Row::fuel(
        "6.3/engine_off/nedc",
        r.result.fuel_l_per_100km,
        Some(4.1),
    ));
    s.notes.push("The thesis estimated 4.1 by subtracting idle fuel over the DP's 173 s of BER and 312 s of motor-only; here DP re-optimises with the engine off, so it may also choose those modes more often.".into());
    Ok(s)
}

pub(super) fn cvt_toggles(model: &str) -> Result<Toggles, String> {
    // Appendix G.3: no CVT losses, no auxiliaries, no drag in the CVT DP runs.
    Ok(Toggles {
        transmission_losses: false,
        ..toggles(model)?
    })
}

pub fn cvt_g2(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section { what: format!("DP of the Civic IMA with the CVT on NEDC (engine on its OOL), without CVT losses, auxiliaries or drag as the thesis's Appendix G.3, {} J grid.", ctx.grid_j), ..Section::default() };
    let car = ctx.car("civic_ima_cvt")?;
    let nedc = cycle("nedc")?;
    for (id, m, th) in G2 {
        let r = dp(&car, &nedc, cvt_toggles(m)?, ctx.grid_j, m)?;
        s.rows
            .push(Row::grams(format!("G.2/{id}"), r.result.fuel_g, Some(th)));
    }
    let measured = ctx.car("civic_ima_cvt_measured")?;
    for (id, m, th) in G2 {
        let r = dp(&measured, &nedc, toggles(m)?, ctx.grid_j, m)?;
        s.rows
            .push(Row::grams(format!("G.2m/{id}"), r.result.fuel_g, Some(th)));
    }
    s.notes.push(MEASURED_NOTE.into());
    Ok(s)
}

/// The G.2 models: id, thesis model, thesis's grams.
const G2: [(&str, &str, f64); 4] = [
    ("basic", "I", 278.0),
    ("battery", "II", 285.3),
    ("em", "III", 289.7),
    ("battery_em", "IV", 295.7),
];

const MEASURED_NOTE: &str = "`G.2m/…`, `G.3m/…`: the same DP with the CVT's losses in, from the measured efficiency map of the Subaru Justy ECVT (ADVISOR's TX_CVT50_SUBARU, `vehicles/civic_ima_cvt_measured.json`); the thesis's G.2 and G.3 leave CVT losses out, so these show what a real CVT would add, not a reproduction.";

pub fn cvt_g3(ctx: &Ctx<'_>) -> Result<Section, String> {
    let mut s = Section {
        what: "The CVT hybrid without brake energy recovery against 60 % BER (Appendix G.5)."
            .into(),
        ..Section::default()
    };
    let car = ctx.car("civic_ima_cvt")?;
    let nedc = cycle("nedc")?;
    for (id, m, th0, th60) in G3 {
        let without = Toggles {
            ber: false,
            ..cvt_toggles(m)?
        };
        let r0 = dp(&car, &nedc, without, ctx.grid_j, m)?;
        let r60 = dp(&car, &nedc, cvt_toggles(m)?, ctx.grid_j, m)?;
        s.rows.push(Row::grams(
            format!("G.3/{id}/ber0"),
            r0.result.fuel_g,
            Some(th0),
        ));
        s.rows.push(Row::grams(
            format!("G.3/{id}/ber60"),
            r60.result.fuel_g,
            Some(th60),
        ));
    }
    let measured = ctx.car("civic_ima_cvt_measured")?;
    for (id, m, th0, th60) in G3 {
        for (ber, th) in [(false, th0), (true, th60)] {
            let t = Toggles { ber, ..toggles(m)? };
            let r = dp(&measured, &nedc, t, ctx.grid_j, m)?;
            let tag = if ber { "ber60" } else { "ber0" };
            s.rows.push(Row::grams(
                format!("G.3m/{id}/{tag}"),
                r.result.fuel_g,
                Some(th),
            ));
        }
    }
    s.notes.push(MEASURED_NOTE.into());
    Ok(s)
}

/// The G.3 models: id, thesis model, thesis's grams without and with BER.
const G3: [(&str, &str, f64, f64); 2] = [
    ("basic", "I", 309.1, 277.9),
    ("battery_em", "IV", 327.7, 295.7),
];
