//! FASTSim 3.1's HEV (`pt_type: HEV`): engine (`fc`) and machine (`em`) side by side ahead of
//! one transmission, a battery (`res`), driven by FASTSim's own rule-based control. Here it
//! becomes the `parallel` layout (engine and machine on one shaft ahead of the gearbox, as the
//! Civic IMA), which is how FASTSim's power flow adds the two: `pwr_fc + pwr_em` into the
//! transmission. Control is this project's (the DP optimum, ECMS, rules), not FASTSim's.

use crate::convert::{body, clutch, curve, engine, positive_fraction, refused, transmission};
use crate::yaml::Found;
use crate::ImportError;
use serde_json::{json, Value};

/// DC voltage given to machine and battery alike: FASTSim has no voltages, and here a voltage
/// is only compared between the two (it changes no result). 201.6 V (168 NiMH cells × 1.2 V)
/// is the nominal voltage of Toyota's Prius packs; for another car it is as good as any.
const ASSUMED_VOLTAGE_V: f64 = 201.6;

/// The HEV's vehicle file: FASTSim's body, engine, machine, battery and transmission.
pub(crate) fn hybrid(
    root: &Found<'_>,
    pt: &Found<'_>,
    notes: &mut Vec<String>,
) -> Result<Value, ImportError> {
    let (engine, gear) = engine(&pt.get("fc")?, &pt.get("fs")?, notes)?;
    let mut body = body(root, notes)?;
    // FASTSim's HEV draws its auxiliaries from the battery (its res.state.pwr_aux_watts; the
    // engine's fc.state.pwr_aux_watts stays 0 while it can).
    body["aux_drive"] = json!("bus");
    body["ber_fraction"] = json!(1.0);
    notes.push(format!(
        "Auxiliaries: pwr_aux_base_watts {:.1} W on the battery bus, as FASTSim's HEV draws them from its battery (res). Braking: ber_fraction 1, every braking joule offered to the machine up to its power, the friction brakes the rest (FASTSim has no recovery share).",
        body["aux_power_w"].as_f64().unwrap_or(0.0)
    ));
    let motor = machine(&pt.get("em")?, &gear, notes)?;
    let battery = battery(&pt.get("res")?, notes)?;
    notes.push(
        "Layout: FASTSim's HEV adds engine and machine power ahead of its transmission (fc + em -> transmission); here the `parallel` layout, engine and machine on one shaft ahead of the 1-speed box, the engine off wherever the control switches it off. FASTSim's own control (pt_cntrl, RGWDB buffers, fc_min_time_on_seconds) is not imported: this project's controllers drive the car.".to_owned(),
    );
    Ok(json!({
        "body": body,
        "architecture": {"type": "parallel"},
        "engine": engine,
        "motor": motor,
        "battery": battery,
        "transmission": transmission(pt, &gear, notes)?,
        "clutch": clutch(&gear, notes),
    }))
}

/// The machine (`em`) as a `power_efficiency_motor` on the engine's shaft.
fn machine(
    em: &Found<'_>,
    gear: &crate::Gearing,
    notes: &mut Vec<String>,
) -> Result<Value, ImportError> {
    let p_max = em.num("pwr_out_max_watts")?;
    if p_max <= 0.0 {
        return Err(refused(
            &format!("{}.pwr_out_max_watts", em.path()),
            &format!("must be > 0, got {p_max}"),
        ));
    }
    let (fractions, efficiencies) = curve(&em.get("eff_interp_achieved")?)?;
    // Full power down to the engine's lowest speed, capped where the motor kinds cap torque.
    let t_max = (p_max / gear.min_speed_rad_s).min(9000.0);
    notes.push(format!(
        "Machine: power_efficiency_motor, em.pwr_out_max_watts {p_max} W both ways and em.eff_interp_achieved (its eff_interp_at_max_input is the same curve over input power). FASTSim's machine has no speed; assumed: on the engine's shaft (same ratio), up to {} rad/s, torque limit {t_max:.1} N·m, no inertia, {ASSUMED_VOLTAGE_V} V.",
        gear.max_speed_rad_s
    ));
    Ok(json!({
        "type": "power_efficiency_motor",
        "source": format!("FASTSim 3.1 {}: pwr_out_max_watts, eff_interp_achieved", em.path()),
        "max_power_w": p_max,
        "power_fractions": fractions,
        "efficiencies": efficiencies,
        "max_speed_rad_s": gear.max_speed_rad_s,
        "max_torque_nm": t_max,
        "rated_voltage_v": ASSUMED_VOLTAGE_V,
    }))
}

/// The battery (`res`) as a `constant_efficiency_battery`: FASTSim's energy, SOC window,
/// start SOC, power limit both ways and constant efficiency.
fn battery(res: &Found<'_>, notes: &mut Vec<String>) -> Result<Value, ImportError> {
    crate::convert::refuse_model(res, "thrml")?;
    let eff = res.get("eff_interp")?;
    let eta = match eff.variant()? {
        ("Constant", Some(x)) => x.number()?,
        (other, _) => {
            return Err(refused(
                eff.path(),
                &format!("must be `Constant`: a `{other}` battery efficiency (over SOC, power or temperature) cannot be represented by constant_efficiency_battery"),
            ))
        }
    };
    positive_fraction(&eff, eta)?;
    let p_max = res.num("pwr_out_max_watts")?;
    let soc = res.get("state")?.num("soc")?;
    notes.push(format!(
        "Battery: constant_efficiency_battery, res.energy_capacity_joules, res.eff_interp {eta} each way, res.min_soc/max_soc, start SOC res.state.soc {soc}, res.pwr_out_max_watts {p_max} W as the charge and discharge limit; {ASSUMED_VOLTAGE_V} V assumed (FASTSim has no voltage; it is only compared with the machine's)."
    ));
    Ok(json!({
        "type": "constant_efficiency_battery",
        "source": format!("FASTSim 3.1 {}: energy_capacity_joules, eff_interp, min_soc, max_soc, state.soc, pwr_out_max_watts", res.path()),
        "energy_capacity_j": res.num("energy_capacity_joules")?,
        "efficiency": eta,
        "soc_min": res.num("min_soc")?,
        "soc_max": res.num("max_soc")?,
        "soc_initial": soc,
        "max_discharge_power_w": p_max,
        "max_charge_power_w": p_max,
        "nominal_voltage_v": ASSUMED_VOLTAGE_V,
    }))
}
