//! FASTSim 3.1's fields to this project's vehicle file: the body, the engine, the gearing, and
//! the notes that name each assumption.

use crate::yaml::Found;
use crate::ImportError;
use serde_json::{json, Value};

/// The gearing of an imported car. FASTSim's components have no speed, so the importer
/// chooses one: engine (and machine) speed = `final_drive_ratio` × wheel speed through a
/// 1-speed box, over `[min_speed_rad_s, max_speed_rad_s]`, full power from the lowest speed
/// up. Fuel and losses depend on power only, so these numbers move no result except where
/// they bind: below `min_speed_rad_s / final_drive_ratio` at the wheels the launch clutch
/// slips (`simulate --set clutch_slip=off` removes its loss, as FASTSim has none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gearing {
    /// Engine speed per wheel speed.
    pub final_drive_ratio: f64,
    /// Lowest (and idle) speed of engine and machine.
    pub min_speed_rad_s: f64,
    /// Highest speed: 200 rad/s at the wheels, 65 m/s on a 0.326 m wheel.
    pub max_speed_rad_s: f64,
}

/// The gearing for an engine of `max_power_w`: ratio 5, speeds 20 to 1000 rad/s, the lowest
/// speed raised where full power there would need more than 9000 N·m (the engine kinds cap
/// torque at 10 000 N·m).
pub fn gearing(max_power_w: f64) -> Gearing {
    Gearing {
        final_drive_ratio: 5.0,
        min_speed_rad_s: (max_power_w / 9000.0).max(20.0),
        max_speed_rad_s: 1000.0,
    }
}

/// Air density FASTSim 3.1 uses in its drag term (its history column says 1.2), measured
/// from its step histories (`../shared/fastsim/README.md`).
const AIR_DENSITY_KG_M3: f64 = 1.17285;
/// Gravity in FASTSim 3.1's equations, measured likewise.
const GRAVITY_M_S2: f64 = 9.8;
/// FASTSim's gasoline (`fs.specific_energy_joules_per_kilogram` of its 2012 Ford Fusion), for
/// files that leave it null; it turns fuel energy into grams only.
const GASOLINE_J_KG: f64 = 43.2e6;

/// The vehicle file of FASTSim vehicle `root` (read from `file`).
pub(crate) fn vehicle(root: &Found<'_>, file: &str) -> Result<Value, ImportError> {
    for key in ["cabin", "hvac"] {
        refuse_model(root, key)?;
    }
    let (pt, fields) = root.get("pt_type")?.variant()?;
    let Some(pt_fields) = fields else {
        return Err(refused("pt_type", &format!("`{pt}` carries no components")));
    };
    let name = root.get("name")?.text()?;
    let mut notes = vec![format!(
        "Imported from FASTSim 3.1 vehicle file {file} (NREL FASTSim, Apache-2.0) by `cargo xtask import fastsim`; every value is FASTSim's except those named below."
    )];
    let out = match pt {
        "Conv" => conventional(root, &pt_fields, &mut notes)?,
        "HEV" => crate::hybrid::hybrid(root, &pt_fields, &mut notes)?,
        "BEV" => {
            return Err(refused(
                "pt_type",
                "`BEV` cannot be represented: this project optimises cars with an engine (a BEV has no energy split to optimise)",
            ))
        }
        "PHEV" | "FCEV" => {
            return Err(refused(
                "pt_type",
                &format!("`{pt}` is not a powertrain this importer represents (it reads Conv and HEV)"),
            ))
        }
        other => {
            return Err(refused(
                "pt_type",
                &format!("`{other}` is not a FASTSim 3.1 powertrain type (Conv, HEV, PHEV, BEV)"),
            ))
        }
    };
    let mut out = out;
    out["name"] = json!(format!("{name} (FASTSim 3.1)"));
    out["notes"] = json!(notes);
    Ok(out)
}

pub(crate) fn refused(field: &str, why: &str) -> ImportError {
    ImportError::field(field, why)
}

/// `key` must be FASTSim's `None` (no thermal, cabin or HVAC model): such models change the
/// fuel with temperature, which nothing here represents.
pub(crate) fn refuse_model(at: &Found<'_>, key: &str) -> Result<(), ImportError> {
    let Some(v) = at.opt(key) else { return Ok(()) };
    match v.variant()? {
        ("None", None) => Ok(()),
        (other, _) => Err(refused(
            v.path(),
            &format!("is a `{other}` model, which cannot be represented here (no temperatures are modelled); import the vehicle without it"),
        )),
    }
}

/// A conventional car: engine, 1-speed box, launch clutch, auxiliaries on the crank.
fn conventional(
    root: &Found<'_>,
    pt: &Found<'_>,
    notes: &mut Vec<String>,
) -> Result<Value, ImportError> {
    let fc = pt.get("fc")?;
    let fs = pt.get("fs")?;
    let (engine, gear) = engine(&fc, &fs, notes)?;
    let alt_eff = match pt.opt("alt_eff") {
        Some(a) => {
            let x = a.number()?;
            positive_fraction(&a, x)?;
            x
        }
        None => 1.0,
    };
    let mut body = body(root, notes)?;
    let aux = body["aux_power_w"].as_f64().unwrap_or(0.0);
    body["aux_power_w"] = json!(aux / alt_eff);
    body["aux_drive"] = json!("crank");
    body["ber_fraction"] = json!(0.0);
    notes.push(format!(
        "Auxiliaries: pwr_aux_base_watts / alt_eff = {:.1} W on the crank, paid by the engine at every step (FASTSim: fuel power = (propulsion + auxiliaries) / η). No battery: every braking joule goes to the friction brakes, as in FASTSim.",
        aux / alt_eff
    ));
    let braking_g_s = braking_fuel_g_s(&engine, aux / alt_eff);
    notes.push(format!(
        "FASTSim's engine carries the auxiliaries while braking, so braking burns their fuel; here a braking step with the clutch closed burns the engine's idle_fuel_g_s, set to that fuel: max(fc.pwr_idle_fuel_watts, P_aux / η(P_aux / P_max)) / LHV = {braking_g_s:.6} g/s."
    ));
    let mut engine = engine;
    engine["idle_fuel_g_s"] = json!(braking_g_s);
    let dfco = pt
        .opt("dfco_cntrl")
        .and_then(|d| d.opt("dfco_enabled"))
        .and_then(|d| d.value.as_bool());
    notes.push(format!(
        "FASTSim runs a conventional engine the whole cycle (deceleration fuel cut-off {}); here the running engine's fuel with no load is fc.pwr_idle_fuel_watts / LHV, and in light braking the wheels may carry part of the crank auxiliaries, which FASTSim always fuels (`--set braking_drives_auxiliaries=off` drives the car as FASTSim does).",
        match dfco {
            Some(true) => "enabled in this file",
            Some(false) | None => "disabled in this file",
        }
    ));
    Ok(json!({
        "body": body,
        "architecture": {"type": "parallel"},
        "engine": engine,
        "transmission": transmission(pt, &gear, notes)?,
        "clutch": clutch(&gear, notes),
    }))
}

pub(crate) fn positive_fraction(at: &Found<'_>, x: f64) -> Result<(), ImportError> {
    if x > 0.0 && x <= 1.0 {
        Ok(())
    } else {
        Err(refused(
            at.path(),
            &format!("must be an efficiency in (0, 1], got {x}"),
        ))
    }
}

/// The body: FASTSim's mass, drag, rolling resistance, wheels and auxiliaries, with the air
/// density and gravity of its equations.
pub(crate) fn body(root: &Found<'_>, notes: &mut Vec<String>) -> Result<Value, ImportError> {
    let ch = root.get("chassis")?;
    let mass = root.get("mass_kilograms").map_err(|_| {
        refused(
            "mass_kilograms",
            "is missing: FASTSim writes the vehicle's total mass there (glider, cargo and components); without it the mass is unknown",
        )
    })?;
    let mass_kg = mass.number()?;
    let wheels = ch.get("num_wheels")?;
    let n = wheels.number()?;
    if n < 1.0 || n.fract() != 0.0 {
        return Err(refused(
            wheels.path(),
            &format!("must be a whole number of wheels, got {n}"),
        ));
    }
    let j_wheel = ch.num("wheel_inertia_kilogram_square_meters")?;
    notes.push(format!(
        "Body: mass_kilograms {mass_kg} kg (FASTSim's sum, cargo {} kg included), drag_coef, frontal_area_square_meters, wheel_rr_coef, wheel_radius_meters; wheel inertia {j_wheel} kg·m² × {n} wheels; air density {AIR_DENSITY_KG_M3} kg/m³ and gravity {GRAVITY_M_S2} m/s², what FASTSim 3.1 computes with (measured from its step histories; its history column says 1.2 kg/m³).",
        ch.opt("cargo_mass_kilograms").and_then(|c| c.value.as_f64()).unwrap_or(0.0)
    ));
    Ok(json!({
        "mass_kg": mass_kg,
        "drag_coefficient": ch.num("drag_coef")?,
        "frontal_area_m2": ch.num("frontal_area_square_meters")?,
        "air_density_kg_m3": AIR_DENSITY_KG_M3,
        "rolling_resistance": ch.num("wheel_rr_coef")?,
        "wheel_radius_m": ch.num("wheel_radius_meters")?,
        "wheel_inertia_kg_m2": j_wheel * n,
        "aux_power_w": root.num("pwr_aux_base_watts")?,
        "ber_fraction": 0.0,
        "gravity_m_s2": GRAVITY_M_S2,
    }))
}

/// FASTSim's efficiency curve `interp` (`{data: {grid: [[fractions]], values: [η]}, strategy:
/// Linear}`): the fractions and efficiencies, refused if not linear over one axis.
pub(crate) fn curve(interp: &Found<'_>) -> Result<(Vec<f64>, Vec<f64>), ImportError> {
    let strategy = interp.get("strategy")?;
    match strategy.value.as_str() {
        Some("Linear") => {}
        _ => return Err(refused(
            strategy.path(),
            "must be `Linear`: another interpolation of the curve cannot be represented exactly",
        )),
    }
    let data = interp.get("data")?;
    let grid = data.get("grid")?;
    let axes = grid.value.as_sequence().map_or(0, Vec::len);
    if axes != 1 {
        return Err(refused(
            grid.path(),
            &format!("must have one axis (the fraction of peak power), got {axes}"),
        ));
    }
    Ok((grid.index(0)?.numbers()?, data.get("values")?.numbers()?))
}

/// The engine (`fc`, with the fuel's heating value from `fs`) and the gearing it needs.
pub(crate) fn engine(
    fc: &Found<'_>,
    fs: &Found<'_>,
    notes: &mut Vec<String>,
) -> Result<(Value, Gearing), ImportError> {
    refuse_model(fc, "thrml")?;
    let p_max = fc.num("pwr_out_max_watts")?;
    if p_max <= 0.0 {
        return Err(refused(
            &format!("{}.pwr_out_max_watts", fc.path()),
            &format!("must be > 0, got {p_max}"),
        ));
    }
    let (fractions, efficiencies) = curve(&fc.get("eff_interp_from_pwr_out")?)?;
    let j_kg = match fs.opt("specific_energy_joules_per_kilogram") {
        Some(e) => e.number()?,
        None => {
            notes.push(format!("fs.specific_energy_joules_per_kilogram is null: {GASOLINE_J_KG} J/kg (FASTSim's gasoline in its 2012 Ford Fusion) turns fuel energy into grams; fuel energy does not depend on it."));
            GASOLINE_J_KG
        }
    };
    let lhv_j_g = j_kg / 1000.0;
    let gear = gearing(p_max);
    notes.push(format!(
        "Engine: power_efficiency_engine, fc.pwr_out_max_watts {p_max} W and fc.eff_interp_from_pwr_out (fuel power = P / η(P / P_max)). FASTSim's engine has no speed; assumed: engine speed = {} × wheel speed, {}-{} rad/s, full power from the lowest speed (torque limit {:.1} N·m), no drag and no inertia (FASTSim models neither). FASTSim's power ramp (fc.pwr_ramp_lag_seconds, pwr_out_max_init_watts) and fs.pwr_out_max_watts are not modelled: full power is available at once.",
        gear.final_drive_ratio, gear.min_speed_rad_s, gear.max_speed_rad_s, p_max / gear.min_speed_rad_s
    ));
    let idle_w = fc
        .opt("pwr_idle_fuel_watts")
        .map(|p| p.number())
        .transpose()?
        .unwrap_or(0.0);
    Ok((
        json!({
            "type": "power_efficiency_engine",
            "source": format!("FASTSim 3.1 {}: pwr_out_max_watts, eff_interp_from_pwr_out", fc.path()),
            "max_power_w": p_max,
            "power_fractions": fractions,
            "efficiencies": efficiencies,
            "min_speed_rad_s": gear.min_speed_rad_s,
            "idle_speed_rad_s": gear.min_speed_rad_s,
            "max_speed_rad_s": gear.max_speed_rad_s,
            "max_torque_nm": p_max / gear.min_speed_rad_s,
            "idle_fuel_g_s": idle_w / lhv_j_g,
            "lhv_j_g": lhv_j_g,
        }),
        gear,
    ))
}

/// FASTSim's transmission (one constant efficiency) as a 1-speed box of the chosen ratio.
pub(crate) fn transmission(
    pt: &Found<'_>,
    gear: &Gearing,
    notes: &mut Vec<String>,
) -> Result<Value, ImportError> {
    let eff = pt.get("transmission")?.get("eff_interp")?;
    let Some(eta) = eff.value.as_f64() else {
        return Err(refused(
            eff.path(),
            "must be one constant efficiency: a transmission efficiency that varies cannot be represented",
        ));
    };
    positive_fraction(&eff, eta)?;
    notes.push(format!(
        "Transmission: transmission.eff_interp {eta} as a 1-speed box (gearbox efficiency {eta}, final drive 1.0) of ratio {} (assumed, see the engine).",
        gear.final_drive_ratio
    ));
    Ok(json!({
        "type": "manual_transmission",
        "gear_ratios": [1.0],
        "final_drive_ratio": gear.final_drive_ratio,
        "gearbox_efficiency": eta,
        "final_drive_efficiency": 1.0,
    }))
}

/// A launch clutch that closes where the engine reaches its lowest speed.
pub(crate) fn clutch(gear: &Gearing, notes: &mut Vec<String>) -> Value {
    let engage = gear.min_speed_rad_s / gear.final_drive_ratio;
    notes.push(format!(
        "Clutch: closes at {engage} rad/s at the wheels, where the engine reaches its lowest speed (FASTSim has none: `--set clutch_slip=off` drops its slip loss)."
    ));
    json!({"type": "friction_clutch", "engage_wheel_speed_rad_s": engage})
}

/// The fuel (g/s) of the engine of `engine` (its JSON) carrying only `aux_w`: FASTSim's fuel
/// while braking, `max(P_idle, P_aux / η(P_aux / P_max)) / LHV` (FASTSim's `Linear` curve,
/// held at its ends).
fn braking_fuel_g_s(engine: &Value, aux_w: f64) -> f64 {
    let nums = |k: &str| -> Vec<f64> {
        engine[k]
            .as_array()
            .map(|a| a.iter().filter_map(Value::as_f64).collect())
            .unwrap_or_default()
    };
    let (xs, es) = (nums("power_fractions"), nums("efficiencies"));
    let num = |k: &str| engine[k].as_f64().unwrap_or(0.0);
    let (p_max, lhv, idle_g_s) = (num("max_power_w"), num("lhv_j_g"), num("idle_fuel_g_s"));
    let x = (aux_w / p_max).clamp(0.0, 1.0);
    let k = xs
        .partition_point(|v| *v <= x)
        .clamp(1, xs.len().max(2) - 1);
    let eta = match (xs.get(k - 1), xs.get(k), es.get(k - 1), es.get(k)) {
        (Some(x0), Some(x1), Some(e0), Some(e1)) => e0 + (x - x0) / (x1 - x0) * (e1 - e0),
        _ => return idle_g_s,
    };
    (aux_w / eta / lhv).max(idle_g_s)
}
