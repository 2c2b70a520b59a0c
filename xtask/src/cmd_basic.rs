//! The small subcommands: cycles, validate, simulate, engine.

use crate::output::write_atomic;
use drivetrain::{Powertrain, VehicleFile};
use std::path::Path;

pub fn cycles(json: bool) -> Result<(), String> {
    let s = cycles::builtin_summaries().map_err(|e| e.to_string())?;
    if json {
        say!(
            "{}",
            serde_json::to_string_pretty(&s).map_err(|e| e.to_string())?
        );
    } else {
        say!("{}", cycles::format_summaries(&s).trim_end());
    }
    Ok(())
}

/// Checks a vehicle (assembled whole), a component or a controller file.
pub fn validate(file: &Path) -> Result<(), String> {
    let text = drivetrain::read_text(file).map_err(|e| e.to_string())?;
    let name = file.display().to_string();
    let tag = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| v.get("type")?.as_str().map(str::to_owned));
    let controller = tag.as_deref().filter(|t| {
        components::kinds()
            .iter()
            .any(|k| k.tag == *t && k.role == "controller")
    });
    let what = match controller {
        Some(t) => {
            rules::controller_from_json(&text).map_err(|e| format!("{name}: {e}"))?;
            format!("controller {t}")
        }
        None => drivetrain::validate_json_in(&name, &text, Some(drivetrain::dir_of(file)))
            .map_err(|e| e.to_string())?,
    };
    eprintln!("{what}");
    let warnings = crate::warnings::of_file(&name, &text, drivetrain::dir_of(file));
    crate::warnings::print(&name, &warnings);
    say!("ok");
    Ok(())
}

/// A preset or vehicle file, assembled; its plausibility warnings go to stderr.
pub fn load(vehicle: &str) -> Result<Powertrain, String> {
    let v = VehicleFile::resolve(vehicle).map_err(|e| e.to_string())?;
    let (car, warnings) = api::assemble(v, vehicle)?;
    crate::warnings::print(vehicle, &warnings);
    Ok(car)
}

pub fn simulate(
    vehicle: &str,
    cycle: &str,
    as_json: bool,
    trajectory: Option<&Path>,
) -> Result<(), String> {
    let car = load(vehicle)?;
    let cyc = cycles::resolve(cycle).map_err(|e| e.to_string())?;
    let t = drivetrain::Toggles::CONVENTIONAL;
    let size = api::simulate::check_run(&car, &cyc, (&t, 1), trajectory.is_some())?;
    if let Some(note) = api::simulate::run_note(&size) {
        eprintln!("simulate: {note}");
    }
    let (res, rows) = api::simulate::run_conventional(&car, &cyc, trajectory.is_some())?;
    let mut json = crate::checks::finite("simulate", &res)?;
    if let (Some(path), Some(rows)) = (trajectory, rows) {
        write_atomic(path, &rows)?;
    }
    // A hybrid without a controller runs as the conventional car it also is: say so.
    let how = if car.is_hybrid() {
        api::simulate::NO_CONTROLLER
    } else {
        api::simulate::CONVENTIONAL
    };
    if as_json {
        if let Some(note) = crate::checks::undefined_per_distance(&mut json, res.distance_km) {
            eprintln!("note: {note}");
        }
        let inputs = api::optimize::Inputs::given(vehicle, cycle);
        let s = api::simulate::conventional_settings(how, &inputs);
        let v = crate::settings::wrap(&json, s)?;
        say!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
        );
    } else {
        say!(
            "{} on {} ({how}): {:.1} g, {} over {:.3} km",
            res.vehicle,
            res.cycle,
            res.fuel_g,
            crate::checks::per_100km(res.fuel_l_per_100km, res.distance_km, 2),
            res.distance_km
        );
        for (name, p) in &res.phases {
            say!(
                "  {name:<22} {:8.1} g {:>14} {:7.3} km",
                p.fuel_g,
                crate::checks::per_100km(p.fuel_l_per_100km, p.distance_km, 2),
                p.distance_km
            );
        }
        say!(
            "  traction energy +{:.0} / {:.0} kJ",
            res.traction_energy_kj.positive,
            res.traction_energy_kj.negative
        );
    }
    Ok(())
}

/// Facts of the engine map that SPEC §1 quotes: idle fuel, sweet spot, fuel on the OOL.
pub fn engine(vehicle: &str, json: bool) -> Result<(), String> {
    let car = load(vehicle)?;
    let e = car.engine();
    let (lo, hi) = (e.min_speed_rad_s(), e.max_speed_rad_s());
    let mut best = (0.0, 0.0, 0.0);
    for i in 0..=300 {
        let w = lo + (hi - lo) * f64::from(i) / 300.0;
        let wot = e.max_torque_nm(w).unwrap_or(0.0);
        for j in 1..=300 {
            let t = wot * f64::from(j) / 300.0;
            if let Ok(eta) = e.efficiency(w, t) {
                if eta > best.0 {
                    best = (eta, w, t);
                }
            }
        }
    }
    let ool_at = |p: f64| {
        let w = car.ool().speed_for_power(p);
        (w, e.fuel_rate_g_s(w, p / w).unwrap_or(f64::NAN))
    };
    let (w10, f10) = ool_at(10_000.0);
    let facts = serde_json::json!({
        "idle_fuel_g_s": e.idle_fuel_g_s,
        "idle_speed_rad_s": e.idle_speed_rad_s,
        "max_efficiency": best.0,
        "max_efficiency_speed_rad_s": best.1,
        "max_efficiency_torque_nm": best.2,
        "max_power_w": e.max_power_w(),
        "ool_10kw_speed_rad_s": w10,
        "ool_10kw_fuel_g_s": f10,
    });
    if json {
        let mut s = serde_json::Map::new();
        s.insert("command".into(), "engine".into());
        s.insert("vehicle".into(), crate::settings::vehicle(vehicle));
        s.insert(
            "search_grid".into(),
            "301 speeds x 300 torques up to WOT".into(),
        );
        s.insert("program".into(), crate::settings::program());
        let v = crate::settings::wrap(&facts, s)?;
        say!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|x| x.to_string())?
        );
    } else {
        say!("idle {:.4} g/s at {:.0} rpm; best efficiency {:.3} at {:.0} rpm, {:.1} N·m; max power {:.1} kW; OOL at 10 kW: {:.0} rpm, {:.3} g/s",
            e.idle_fuel_g_s, e.idle_speed_rad_s * 30.0 / std::f64::consts::PI, best.0, best.1 * 30.0 / std::f64::consts::PI, best.2, e.max_power_w() / 1e3, w10 * 30.0 / std::f64::consts::PI, f10);
    }
    Ok(())
}
