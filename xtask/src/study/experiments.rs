//! The experiments of the study, one function each, returning rows, figures and CSVs.

use super::figures::Series;
use super::plots;
use super::{Ctx, Row, Section};
use crate::output::trajectory_csv;
use drivetrain::{Powertrain, Toggles};
use problem::{GearMode, Spec};

fn car(name: &str) -> Result<Powertrain, String> {
    crate::cmd_basic::load(name)
}

fn cycle(name: &str) -> Result<cycles::Cycle, String> {
    cycles::resolve(name).map_err(|e| e.to_string())
}

fn toggles(model: &str) -> Result<Toggles, String> {
    Toggles::model(model).ok_or_else(|| format!("unknown model {model}"))
}

fn dp(
    car: &Powertrain,
    cyc: &cycles::Cycle,
    t: Toggles,
    grid_j: f64,
    label: &str,
) -> Result<problem::Run, String> {
    let spec = Spec {
        toggles: t,
        grid_j,
        gear: GearMode::Cycle,
    };
    problem::optimize_named(car, cyc, &spec, label).map_err(|e| format!("model {label}: {e}"))
}

fn conventional(
    ids: &str,
    vehicle: &str,
    thesis: [f64; 3],
    sec: &mut Section,
) -> Result<(), String> {
    let car = car(vehicle)?;
    let nedc = cycle("nedc")?;
    let t = Toggles {
        idle_stop: false,
        ..toggles("VII")?
    };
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

pub fn conventional_31(_: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: "Backward simulation of NEDC with the prescribed gears (one lower where the engine cannot deliver), all losses, 300 W auxiliaries on the crank, engine idling at standstill. City = the four ECE-15 cycles, highway = EUDC.".into(), ..Section::default() };
    conventional("3.1/jazz_mt", "jazz_1.4_mt", [7.0, 5.0, 5.6], &mut s)?;
    conventional(
        "3.1/civic_1.3",
        "civic_1.3_conventional",
        [7.1, 5.1, 5.8],
        &mut s,
    )?;
    s.notes.push("The Willans engine model was calibrated once, on the Jazz MT, together with the thesis's idle fuel (0.076 g/s), sweet spot (32 %) and OOL fuel at 10 kW (0.737 g/s); the other vehicles use it untuned.".into());
    s.notes.push("The Civic runs Appendix D's final drive of 3.0, much taller than the Jazz's 4.111; with 4.111 the same Civic gives 7.26 / 5.01 / 5.84 l/100 km (`cargo xtask simulate` on an edited copy), close to the thesis, which suggests the thesis's Civic model had a shorter final drive.".into());
    s.notes.push("The thesis's combined 5.6 for the Jazz is not the distance-weighted mean of its own 7.0 and 5.0 (5.74).".into());
    Ok(s)
}

pub fn conventional_32(_: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: "The Civic with its engine scaled to 1.6 l at equal mean effective pressures (WOT torque, friction and pumping scale with displacement).".into(), ..Section::default() };
    conventional(
        "3.2/civic_1.6",
        "civic_1.6_conventional",
        [8.4, 5.4, 6.5],
        &mut s,
    )?;
    Ok(s)
}

pub fn conventional_g1(_: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: "Conventional Jazz and Civic with the CVT, engine speed on its optimal operating line within the ratio range (Appendix G).".into(), ..Section::default() };
    conventional("G.1/jazz_cvt", "jazz_1.4_cvt", [6.46, 4.72, 5.38], &mut s)?;
    conventional(
        "G.1/ima_cvt",
        "civic_cvt_conventional",
        [6.69, 4.92, 5.59],
        &mut s,
    )?;
    s.notes.push("The thesis's CVT efficiency map (figure G.5) was lost; our loss-torque coefficients (pump 2 N·m + 0.004 N·m/(rad/s), 3 % mechanical) are assumptions, and OOL tracking is idealised (no ratio-change dynamics).".into());
    Ok(s)
}

pub fn traction(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: "Energy at the wheels of the Civic (with lumped rotating inertia), and the thesis's drive-power convention: positive = wheel energy + 300 W auxiliaries over the cycle, negative = the 60 % BER share of the braking energy.".into(), ..Section::default() };
    let car = car("civic_1.3_conventional")?;
    let t = Toggles {
        idle_stop: false,
        ..toggles("VII")?
    };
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

pub fn grid_54(_: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: "Model I (basic) on NEDC at three grid steps; the 1000 and 500 J grids are subsets of the 100 J grid, so the optimum can only fall as the grid is refined.".into(), ..Section::default() };
    let car = car("civic_ima_mt")?;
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

pub fn components_55(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: format!("DP optimum on NEDC, prescribed gears, {} J grid, for the thesis's models adding one loss at a time.", ctx.grid_j), ..Section::default() };
    let car = car("civic_ima_mt")?;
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
            &ctx.figures_dir,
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
                &ctx.figures_dir,
                "torque_split_V.svg",
                "Torque split, model V (DP, NEDC)",
                &r.points,
            )?;
            s.figures.push(("torque_split_V.svg".into(), "Torque split of the model-V optimum: engine and motor torque against the drive torque at the gearbox input".into()));
            plots::soc(
                &ctx.figures_dir,
                "soc_V.svg",
                "SOC of the model-V optimum on NEDC",
                &[("DP model V", &r.soc)],
            )?;
            s.figures.push((
                "soc_V.svg".into(),
                "Battery SOC along the model-V optimum".into(),
            ));
            plots::engine_map(
                &ctx.figures_dir,
                "engine_map_V.svg",
                "Engine operating points, model V",
                &car,
                &r.points,
            )?;
            s.figures.push(("engine_map_V.svg".into(), "Engine operating points of the model-V optimum over the BSFC map, with WOT and OOL".into()));
            plots::motor_map(
                &ctx.figures_dir,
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

pub fn eta_s_57(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: format!("Model VI: the basic model with a constant efficiency η_s of battery and motor together, swept from 0 to 1 ({} J grid).", ctx.grid_j), ..Section::default() };
    let car = car("civic_ima_mt")?;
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
    for (m, th) in [("II", 4.06), ("III", 4.12), ("IV", 4.23)] {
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
        let _ = th;
    }
    plots::curve(
        &ctx.figures_dir,
        "fuel_vs_eta_s.svg",
        "Fuel against the constant efficiency of battery + motor (model VI)",
        "η_s [-]",
        "fuel [l/100 km]",
        vec![
            Series::line("model VI", pts),
            Series::dots("models II-IV at their mean η_s", means),
        ],
    )?;
    s.figures.push(("fuel_vs_eta_s.svg".into(), "Fuel of the DP optimum against a constant η_s (line) and models II–IV at their mean efficiencies (dots), as the thesis's figure 5.7".into()));
    Ok(s)
}

pub fn modes_56(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: format!("The full IMA with idle stop, BER and charging switched on step by step (DP, NEDC, {} J grid); model V on FTP-75.", ctx.grid_j), ..Section::default() };
    let car = car("civic_ima_mt")?;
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

pub fn engine_off_63(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: "Model V with the engine switched off, not idling, in motor-only and braking modes (the thesis's recommendation, §6.3), solved by DP.".into(), ..Section::default() };
    let car = car("civic_ima_mt")?;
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

fn cvt_toggles(model: &str) -> Result<Toggles, String> {
    // Appendix G.3: no CVT losses, no auxiliaries, no drag in the CVT DP runs.
    Ok(Toggles {
        transmission_losses: false,
        ..toggles(model)?
    })
}

pub fn cvt_g2(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: format!("DP of the Civic IMA with the CVT on NEDC (engine on its OOL), without CVT losses, auxiliaries or drag as the thesis's Appendix G.3, {} J grid.", ctx.grid_j), ..Section::default() };
    let car = car("civic_ima_cvt")?;
    let nedc = cycle("nedc")?;
    for (id, m, th) in [
        ("basic", "I", 278.0),
        ("battery", "II", 285.3),
        ("em", "III", 289.7),
        ("battery_em", "IV", 295.7),
    ] {
        let r = dp(&car, &nedc, cvt_toggles(m)?, ctx.grid_j, m)?;
        s.rows
            .push(Row::grams(format!("G.2/{id}"), r.result.fuel_g, Some(th)));
    }
    Ok(s)
}

pub fn cvt_g3(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section {
        what: "The CVT hybrid without brake energy recovery against 60 % BER (Appendix G.5)."
            .into(),
        ..Section::default()
    };
    let car = car("civic_ima_cvt")?;
    let nedc = cycle("nedc")?;
    for (id, m, th0, th60) in [
        ("basic", "I", 309.1, 277.9),
        ("battery_em", "IV", 327.7, 295.7),
    ] {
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
    Ok(s)
}

pub fn grid_series(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: "Model V on NEDC at grid steps from 1000 J down (each coarser grid a subset of the finer ones where the steps divide).".into(), ..Section::default() };
    let car = car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    let mut grids = if ctx.quick {
        vec![1000.0, 500.0]
    } else {
        vec![1000.0, 500.0, 200.0, 100.0, 50.0]
    };
    if ctx.fine {
        grids.push(10.0);
    }
    let mut pts = Vec::new();
    for g in grids {
        let r = dp(&car, &nedc, toggles("V")?, g, "V")?;
        s.rows.push(Row::fuel(
            format!("grid/{g:.0}J"),
            r.result.fuel_l_per_100km,
            None,
        ));
        s.rows.push(Row::other(
            format!("grid/{g:.0}J/solve_seconds"),
            "solve time",
            "s",
            r.result.solve_seconds,
            None,
        ));
        pts.push((g, r.result.fuel_l_per_100km));
    }
    plots::curve(
        &ctx.figures_dir,
        "fuel_vs_grid.svg",
        "Fuel of the model-V optimum against the grid step",
        "grid step [J]",
        "fuel [l/100 km]",
        vec![Series::line("model V, NEDC", pts)],
    )?;
    s.figures.push((
        "fuel_vs_grid.svg".into(),
        "Grid convergence of the model-V optimum".into(),
    ));
    Ok(s)
}

pub fn beyond(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: "Beyond the thesis: the gear chosen per step and control for the lowest fuel (no shift cost), against the prescribed gears; both together with the engine switched off when unloaded; and the battery's SOC dependence kept inside the DP.".into(), ..Section::default() };
    let car = car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    let t = toggles("V")?;
    let run = |t: Toggles, gear| {
        problem::optimize_named(
            &car,
            &nedc,
            &Spec {
                toggles: t,
                grid_j: ctx.grid_j,
                gear,
            },
            "V",
        )
        .map_err(|e| e.to_string())
    };
    let opt = run(t, GearMode::Optimal)?;
    s.rows.push(Row::fuel(
        "beyond/V/optimal_gears",
        opt.result.fuel_l_per_100km,
        None,
    ));
    let both = run(
        Toggles {
            engine_off_unloaded: true,
            ..t
        },
        GearMode::Optimal,
    )?;
    s.rows.push(Row::fuel(
        "beyond/V/optimal_gears_engine_off",
        both.result.fuel_l_per_100km,
        None,
    ));
    // The thesis held the battery at SOC 0.5 inside the DP (§2.4.3); here V_oc and R follow
    // the state's own SOC. The state-dependent solve is slower, so both run on a 500 J grid.
    let g = if ctx.quick { 1000.0 } else { 500.0 };
    let spec = Spec {
        toggles: t,
        grid_j: g,
        gear: GearMode::Cycle,
    };
    let fixed = problem::optimize_named(&car, &nedc, &spec, "V").map_err(|e| e.to_string())?;
    let varying =
        problem::optimize_soc_dependent(&car, &nedc, &spec, 6, "V").map_err(|e| e.to_string())?;
    s.rows.push(Row::fuel(
        format!("beyond/V/battery_at_soc_0.5/{g:.0}J"),
        fixed.result.fuel_l_per_100km,
        None,
    ));
    s.rows.push(Row::fuel(
        format!("beyond/V/battery_soc_dependent/{g:.0}J"),
        varying.result.fuel_l_per_100km,
        None,
    ));
    s.rows.push(Row::other(
        format!("beyond/V/battery_soc_dependent/{g:.0}J/solve_seconds"),
        "solve time",
        "s",
        varying.result.solve_seconds,
        None,
    ));
    s.notes.push(format!(
        "SOC-dependent battery: costs at 6 SOCs from 0.3 to 0.8, linear in between, solved by the state-dependent DP ({g} J grid, {:.1} s); the fuel given is the path's at its exact SOCs. The thesis's SOC-independence assumption moves the optimum by {:+.3} %.",
        varying.result.solve_seconds,
        (varying.result.fuel_g / fixed.result.fuel_g - 1.0) * 100.0
    ));
    Ok(s)
}

/// The cycles of the robustness table: built-ins, then those read from `../shared/cycles/`.
pub fn robustness_cycles(quick: bool) -> Vec<(String, Result<cycles::Cycle, String>)> {
    let mut out: Vec<(String, Result<cycles::Cycle, String>)> = Vec::new();
    if quick {
        out.push(("nedc".into(), cycle("nedc")));
        return out;
    }
    for name in ["ftp75", "udds", "hwfet"] {
        out.push((name.into(), cycle(name)));
    }
    let shared = crate::project_root()
        .join("..")
        .join("shared")
        .join("cycles");
    for (name, file) in [("us06", "us06.csv"), ("wltc_3b", "wltc_3b.csv")] {
        let path = shared.join(file);
        if path.exists() {
            out.push((
                name.into(),
                cycles::load(&path, &cycles::LoadOptions::default()).map_err(|e| e.to_string()),
            ));
        }
    }
    out
}

pub fn robustness_dp(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: format!("The DP optimum of model V on each cycle ({} J grid), the reference for the rule-based controllers derived on NEDC. UDDS, HWFET and the cycles read from `../shared/cycles/` run on the default gear schedule.", ctx.grid_j), ..Section::default() };
    let car = car("civic_ima_mt")?;
    let mut failures = Vec::new();
    for (name, cyc) in robustness_cycles(ctx.quick) {
        match cyc.and_then(|c| dp(&car, &c, toggles("V").unwrap_or_default(), ctx.grid_j, "V")) {
            Ok(r) => s.rows.push(Row::fuel(
                format!("robustness/{name}/dp"),
                r.result.fuel_l_per_100km,
                None,
            )),
            Err(e) => failures.push(format!("{name}: {e}")),
        }
    }
    // A cycle the car cannot follow is a finding, not a failure of the study.
    for f in failures {
        s.notes.push(format!("Not drivable, so no optimum: {f}."));
    }
    Ok(s)
}

fn rule_run(
    car: &Powertrain,
    cyc: &cycles::Cycle,
    controller: &mut dyn rules::Controller,
    t: &Toggles,
    repeat: usize,
) -> Result<rules::RuleRun, String> {
    let opts = rules::SimOptions {
        repeat,
        soc0: None,
        best_effort: false,
    };
    rules::simulate(car, cyc, controller, t, &opts).map_err(|e| e.to_string())
}

pub fn power_split_61(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: "The thesis's power-split rules (§6.1: BER below 0, motor only to 5.2 kW, charge P_em = −0.4 (P_v − 1000 W) to 12 kW, engine only to 25 kW, assist P_em = 0.66 (P_v − 25 kW) above) simulated forward with the battery SOC; raw and SOC-corrected fuel, with and without the charge-sustaining wrapper (§6.1.2).".into(), ..Section::default() };
    let car = car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    let t = toggles("V")?;
    let mut ps = rules::controller_by_name_or_path("power-split").map_err(|e| e.to_string())?;
    let raw = rule_run(&car, &nedc, ps.as_mut(), &t, 1)?;
    s.rows.push(Row::fuel(
        "6.1/power_split/nedc_raw",
        raw.fuel_l_per_100km,
        Some(4.42),
    ));
    s.rows.push(Row::fuel(
        "6.1/power_split/nedc_corrected",
        raw.fuel_corrected_l_per_100km,
        Some(4.62),
    ));
    s.rows.push(Row::other(
        "6.1/power_split/nedc_delta_soc",
        "SOC end − start",
        "-",
        raw.delta_soc,
        None,
    ));
    let mut cs = rules::controller_by_name_or_path("power-split-cs").map_err(|e| e.to_string())?;
    let with_cs = rule_run(&car, &nedc, cs.as_mut(), &t, 1)?;
    s.rows.push(Row::fuel(
        "6.1/power_split/nedc_cs",
        with_cs.fuel_corrected_l_per_100km,
        Some(4.67),
    ));
    let mut traces: Vec<(String, Vec<f64>)> = vec![("power split, NEDC".into(), raw.soc.clone())];
    for n in [3usize, 5] {
        let mut cs =
            rules::controller_by_name_or_path("power-split-cs").map_err(|e| e.to_string())?;
        let r = rule_run(&car, &nedc, cs.as_mut(), &t, n)?;
        s.rows.push(Row::other(
            format!("6.1/power_split_cs/{n}x_nedc/soc_min"),
            "lowest SOC",
            "-",
            r.soc_min_reached,
            Some(0.3),
        ));
        s.rows.push(Row::fuel(
            format!("6.1/power_split_cs/{n}x_nedc"),
            r.fuel_corrected_l_per_100km,
            None,
        ));
        if n == 3 {
            traces.push((
                "power split + charge sustaining, 3 x NEDC".into(),
                r.soc.clone(),
            ));
        }
    }
    if !ctx.quick {
        let mut ps = rules::controller_by_name_or_path("power-split").map_err(|e| e.to_string())?;
        let ftp = rule_run(&car, &cycle("ftp75")?, ps.as_mut(), &t, 1)?;
        s.rows.push(Row::fuel(
            "6.1/power_split/ftp",
            ftp.fuel_corrected_l_per_100km,
            Some(5.09),
        ));
        s.rows.push(Row::fuel(
            "6.1/power_split/ftp_raw",
            ftp.fuel_l_per_100km,
            None,
        ));
    }
    let refs: Vec<(&str, &[f64])> = traces
        .iter()
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect();
    plots::soc(
        &ctx.figures_dir,
        "soc_power_split.svg",
        "SOC under the power-split rules",
        &refs,
    )?;
    s.figures.push(("soc_power_split.svg".into(), "SOC under the thesis's power split on NEDC, and with charge sustaining over three NEDCs (thesis figure 6.5)".into()));
    plots::power_split(
        &ctx.figures_dir,
        "power_split_rules.svg",
        "Power split of the power-split rules (NEDC)",
        &raw.points,
    )?;
    s.figures.push((
        "power_split_rules.svg".into(),
        "Engine and motor power under the power-split rules on NEDC".into(),
    ));
    s.csv.push((
        "rules_power_split_nedc.csv".into(),
        rules::trajectory_csv(&raw).into_bytes(),
    ));
    s.notes.push(format!("SOC correction: the energy difference is charged at the most efficient charging point found from the maps (thesis figure 6.4): {:.1} kW of engine power at {:.0} rpm, {:.3e} g per joule stored. The thesis used 10 kW at 0.737 g/s and counted all 10 kW as stored.", raw.charge_point.engine_w / 1e3, raw.charge_point.speed_rad_s * 30.0 / std::f64::consts::PI, raw.charge_point.fuel_g_per_j));
    s.notes.push(format!("Without the wrapper the rules run into the SOC window (lowest SOC {:.3}); the simulator then cuts the battery power back ({} fallback steps), so raw fuel is below the DP's only because the battery ends {:.3} lower.", raw.soc_min_reached, raw.fallback_steps, -raw.delta_soc));
    Ok(s)
}

pub fn torque_split_62(ctx: &Ctx) -> Result<Section, String> {
    let mut s = Section { what: "A torque-split controller (regions on the torque at the gearbox input, §6.2) derived from the model-V DP optimum on NEDC: majority mode per torque bin, least-squares laws inside the regions, then a compass search on the thresholds minimising SOC-corrected fuel on NEDC. Tested on NEDC and, unchanged, on FTP-75 and the robustness cycles.".into(), ..Section::default() };
    let car = car("civic_ima_mt")?;
    let nedc = cycle("nedc")?;
    let t = toggles("V")?;
    let dp_run = dp(&car, &nedc, t, ctx.grid_j, "V")?;
    let derived = rules::derive(
        &car,
        &nedc,
        &dp_run,
        rules::RuleKind::TorqueSplit,
        &t,
        &rules::DeriveOptions::default(),
    )
    .map_err(|e| e.to_string())?;
    let mut c = derived.controller.clone_box();
    let r = rule_run(&car, &nedc, c.as_mut(), &t, 1)?;
    s.rows.push(Row::fuel(
        "6.2/torque_split/nedc",
        r.fuel_l_per_100km,
        Some(4.62),
    ));
    s.rows.push(Row::fuel(
        "6.2/torque_split/nedc_corrected",
        r.fuel_corrected_l_per_100km,
        Some(4.61),
    ));
    s.rows.push(Row::fuel(
        "6.2/dp/nedc",
        dp_run.result.fuel_l_per_100km,
        Some(4.57),
    ));
    s.rows.push(Row::other(
        "6.2/torque_split/nedc_vs_dp",
        "corrected fuel above DP",
        "%",
        (r.fuel_corrected_g / dp_run.result.fuel_g - 1.0) * 100.0,
        Some((4.61 / 4.57 - 1.0) * 100.0),
    ));
    let mut c5 = derived.controller.clone_box();
    let r5 = rule_run(&car, &nedc, c5.as_mut(), &t, 5)?;
    s.rows.push(Row::other(
        "6.2/torque_split/5x_nedc/soc_min",
        "lowest SOC",
        "-",
        r5.soc_min_reached,
        None,
    ));
    s.rows.push(Row::other(
        "6.2/torque_split/5x_nedc/soc_max",
        "highest SOC",
        "-",
        r5.soc_max_reached,
        None,
    ));
    if !ctx.quick {
        let ftp = cycle("ftp75")?;
        let dp_ftp = dp(&car, &ftp, t, ctx.grid_j, "V")?;
        let mut c = derived.controller.clone_box();
        let rf = rule_run(&car, &ftp, c.as_mut(), &t, 1)?;
        s.rows.push(Row::fuel(
            "6.2/torque_split/ftp",
            rf.fuel_corrected_l_per_100km,
            Some(4.8),
        ));
        s.rows.push(Row::fuel(
            "6.2/torque_split/ftp_raw",
            rf.fuel_l_per_100km,
            None,
        ));
        s.rows.push(Row::other(
            "6.2/torque_split/ftp_vs_dp",
            "corrected fuel above DP",
            "%",
            (rf.fuel_corrected_g / dp_ftp.result.fuel_g - 1.0) * 100.0,
            Some(0.0),
        ));
    }
    plots::soc(
        &ctx.figures_dir,
        "soc_dp_vs_rules.svg",
        "SOC: DP optimum against the derived torque split (NEDC)",
        &[("DP model V", &dp_run.soc), ("torque split", &r.soc)],
    )?;
    s.figures.push((
        "soc_dp_vs_rules.svg".into(),
        "SOC along the DP optimum and under the torque-split rules derived from it".into(),
    ));
    plots::torque_split(
        &ctx.figures_dir,
        "torque_split_rules.svg",
        "Torque split of the derived rules (NEDC)",
        &r.points,
    )?;
    s.figures.push((
        "torque_split_rules.svg".into(),
        "Engine and motor torque under the derived torque-split rules".into(),
    ));
    plots::soc(
        &ctx.figures_dir,
        "soc_torque_split_5x.svg",
        "SOC under the torque split over five NEDCs",
        &[("torque split, 5 x NEDC", &r5.soc)],
    )?;
    s.figures.push((
        "soc_torque_split_5x.svg".into(),
        "The torque split sustains the SOC over five NEDCs (thesis figure 6.10)".into(),
    ));
    s.csv.push((
        "rules_torque_split_nedc.csv".into(),
        rules::trajectory_csv(&r).into_bytes(),
    ));
    s.csv.push((
        "rules_torque_split.json".into(),
        serde_json::to_string_pretty(&derived.controller)
            .map_err(|e| e.to_string())?
            .into_bytes(),
    ));
    s.notes.push(format!(
        "The derivation's own report:\n\n```\n{}\n```",
        derived.report.trim_end()
    ));
    if !ctx.quick {
        let mut fails = Vec::new();
        for (name, cyc) in robustness_cycles(false) {
            let Ok(cyc) = cyc else { continue };
            let dpr = dp(&car, &cyc, t, ctx.grid_j, "V");
            let mut c = derived.controller.clone_box();
            match rule_run(&car, &cyc, c.as_mut(), &t, 1) {
                Ok(rr) => {
                    s.rows.push(Row::fuel(
                        format!("robustness/{name}/torque_split"),
                        rr.fuel_corrected_l_per_100km,
                        None,
                    ));
                    if let Ok(d) = dpr {
                        s.rows.push(Row::other(
                            format!("robustness/{name}/torque_split_vs_dp"),
                            "corrected fuel above DP",
                            "%",
                            (rr.fuel_corrected_g / d.result.fuel_g - 1.0) * 100.0,
                            None,
                        ));
                    }
                }
                Err(e) => fails.push(format!("{name}: {e}")),
            }
        }
        for f in fails {
            s.notes.push(format!("Rules not drivable on {f}."));
        }
    } else {
        let mut c = derived.controller.clone_box();
        let rr = rule_run(&car, &nedc, c.as_mut(), &t, 1)?;
        s.rows.push(Row::fuel(
            "robustness/nedc/torque_split",
            rr.fuel_corrected_l_per_100km,
            None,
        ));
    }
    Ok(s)
}
