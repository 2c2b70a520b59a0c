//! The chapter-6 figures of the README: `cargo run --release -p rules --example results`.
//! Power split (thesis table), derived torque split, engine-off variant, and the robustness
//! table over cycles (all built in, US06 and WLTC 3b included).

use drivetrain::{Powertrain, Toggles, VehicleFile};
use rules::{
    derive, dp_fuel_at_end_soc, simulate, ChargeSustaining, Controller, DeriveOptions, PowerSplit,
    RuleKind, RuleRun, SimOptions,
};

type Res<T> = Result<T, Box<dyn std::error::Error>>;

fn cycle(name: &str) -> Res<cycles::Cycle> {
    Ok(cycles::by_name(name)?)
}

fn dp(car: &Powertrain, c: &cycles::Cycle, t: Toggles) -> Res<problem::Run> {
    let spec = problem::Spec {
        toggles: t,
        grid_j: 100.0,
        gear: problem::GearMode::Cycle,
        best_effort: false,
    };
    Ok(problem::optimize_named(car, c, &spec, "V")?)
}

fn line(name: &str, r: &RuleRun, dp: Option<&problem::Run>) -> Res<String> {
    let mut s = format!(
        "| {name} | {:.1} | {:.2} | {:+.3} | {:.2} | {} |",
        r.fuel_g, r.fuel_l_per_100km, r.delta_soc, r.fuel_corrected_l_per_100km, r.fallback_steps
    );
    match dp {
        Some(dp) => {
            let same = dp_fuel_at_end_soc(dp, r.soc_end)?;
            s += &format!(
                " {:.2} | {:+.1} % | {:+.1} % |",
                dp.result.fuel_l_per_100km,
                100.0 * (r.fuel_corrected_g / dp.result.fuel_g - 1.0),
                100.0 * (r.fuel_g / same - 1.0)
            );
        }
        None => s += " – | – | – |",
    }
    Ok(s)
}

fn main() -> Res<()> {
    let car = Powertrain::assemble(VehicleFile::resolve("civic_ima_mt")?)?;
    let t = Toggles::model("V").ok_or("model V")?;
    let off = Toggles {
        engine_off_unloaded: true,
        ..t
    };
    let cp = rules::charging_optimum(&car, &t)?;
    println!(
        "charging optimum (fig. 6.4): {:.1} kW engine at {:.0} rpm, {:.3} g/s, stores {:.2} kW, eta {:.3}, {:.3e} g/J\n",
        cp.engine_w / 1e3,
        cp.speed_rad_s * 30.0 / std::f64::consts::PI,
        cp.fuel_g_s,
        cp.stored_w / 1e3,
        cp.efficiency,
        cp.fuel_g_per_j
    );
    let nedc = cycle("nedc")?;
    let ftp = cycle("ftp75")?;
    let dp_nedc = dp(&car, &nedc, t)?;
    let dp_ftp = dp(&car, &ftp, t)?;
    let one = SimOptions::default();
    let head = "| run | fuel g | l/100 km | ΔSOC | corrected l/100 km | fallbacks | DP l/100 km | corrected vs DP | raw vs DP at same end SOC |\n|---|---|---|---|---|---|---|---|---|";
    println!("{head}");
    let mut ps = PowerSplit::default();
    let r = simulate(&car, &nedc, &mut ps, &t, &one)?;
    println!(
        "{}",
        line("power split, NEDC (thesis 4.42 / 4.62)", &r, Some(&dp_nedc))?
    );
    let mut cs = ChargeSustaining::new(Box::new(PowerSplit::default()));
    let r = simulate(&car, &nedc, &mut cs, &t, &one)?;
    println!(
        "{}",
        line(
            "power split + charge sustaining, NEDC (4.67)",
            &r,
            Some(&dp_nedc)
        )?
    );
    let r = simulate(
        &car,
        &nedc,
        &mut cs,
        &t,
        &SimOptions {
            repeat: 5,
            ..Default::default()
        },
    )?;
    let name = format!(
        "power split + CS, 5 x NEDC (SOC {:.3}…{:.3})",
        r.soc_min_reached, r.soc_max_reached
    );
    println!("{}", line(&name, &r, None)?);
    let r = simulate(&car, &ftp, &mut ps, &t, &one)?;
    println!("{}", line("power split, FTP-75 (5.09)", &r, Some(&dp_ftp))?);
    let r = simulate(&car, &ftp, &mut cs, &t, &one)?;
    println!("{}", line("power split + CS, FTP-75", &r, Some(&dp_ftp))?);
    let dp_off = dp(&car, &nedc, off)?;
    let r = simulate(&car, &nedc, &mut ps, &off, &one)?;
    println!(
        "{}",
        line(
            "power split, engine off in M/BER, NEDC (thesis 6.3: 4.1)",
            &r,
            Some(&dp_off)
        )?
    );

    let t0 = std::time::Instant::now();
    let d = derive(
        &car,
        &nedc,
        &dp_nedc,
        RuleKind::TorqueSplit,
        &t,
        &DeriveOptions::default(),
    )?;
    println!(
        "\n{}derivation took {:.2} s",
        d.report,
        t0.elapsed().as_secs_f64()
    );
    println!("rules.json: {}\n", serde_json::to_string(&d.controller)?);
    let dp_ps = derive(
        &car,
        &nedc,
        &dp_nedc,
        RuleKind::PowerSplit,
        &t,
        &DeriveOptions::default(),
    )?;
    println!(
        "derived power split: {}\n",
        serde_json::to_string(&dp_ps.controller)?
    );
    let cycles_list = ["nedc", "ftp75", "udds", "hwfet", "us06", "wltc_3b"];
    println!("{head}");
    for name in cycles_list {
        let c = cycle(name)?;
        let dp_c = dp(&car, &c, t);
        if let Err(e) = &dp_c {
            println!("| DP on {name} fails: {e} |");
        }
        let best = SimOptions {
            best_effort: true,
            ..one
        };
        for (label, ctl) in [
            ("torque split", &d.controller),
            ("power split", &dp_ps.controller),
        ] {
            let mut ctl: Box<dyn Controller> = ctl.clone();
            let r = simulate(&car, &c, ctl.as_mut(), &t, &best)?;
            let mut what = format!("{label} (NEDC-derived), {name}");
            if r.unmet_energy_j > 0.0 {
                what += &format!(" (unmet {:.0} kJ)", r.unmet_energy_j / 1e3);
            }
            println!("{}", line(&what, &r, dp_c.as_ref().ok())?);
        }
    }
    let dts = dp_off.result.fuel_l_per_100km;
    let d_off = derive(
        &car,
        &nedc,
        &dp_off,
        RuleKind::TorqueSplit,
        &off,
        &DeriveOptions::default(),
    )?;
    println!(
        "\nengine off in M/BER: DP {dts:.3} l/100 km; derived torque split:\n{}",
        d_off.report
    );
    Ok(())
}
