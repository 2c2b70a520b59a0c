//! ADVISOR data for tests: the project's shipped copies (`data/advisor/*.json`, already in the
//! `tabulated_engine` / `tabulated_motor` format), and adapters from ADVISOR's own JSON exports
//! in `../shared/data/advisor/` that check those copies where that folder exists.

use serde_json::{json, Value};

/// A shipped copy by name (`FC_INSIGHT`), from `data/advisor/` of this repository.
pub fn shipped(name: &str) -> Value {
    let path = test_support::project_file(&format!("data/advisor/{name}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path:?}: {e}"))
}

/// The shipped Insight engine, with the idle fuel it ships with (the map's value at its lowest
/// speed and torque, an upper bound, since the map has no zero-torque column) or without it.
pub fn insight_engine(with_idle_fuel: bool) -> Value {
    let mut e = shipped("FC_INSIGHT");
    assert_eq!(e["idle_fuel_g_s"], e["fuel_map_g_s"][0][0]);
    if !with_idle_fuel {
        e.as_object_mut().map(|o| o.remove("idle_fuel_g_s"));
    }
    e
}

/// The shipped Insight motor (`MC_INSIGHT_draft`, 144 V).
pub fn insight_motor() -> Value {
    shipped("MC_INSIGHT_draft")
}

/// The numbers of an array field `v[key]` of a shipped copy.
pub fn nums(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is an array"))
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// The rows of a 2-D field `v[key]` of a shipped copy.
pub fn table(v: &Value, key: &str) -> Vec<Vec<f64>> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is an array"))
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect()
}

/// ADVISOR's own export by name from `../shared/data/advisor/`; `None` (a visible skip) when
/// that folder is absent, a failure then if `HYBRID_EMS_REQUIRE_SHARED=1`.
pub fn shared(name: &str) -> Option<Value> {
    let path = test_support::shared(&format!("data/advisor/{name}.json"))?;
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{path:?} (shared ADVISOR data, read-only): {e}"));
    Some(serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path:?}: {e}")))
}

/// The numbers of an array field `v[key]["values"]`.
pub fn values(v: &Value, key: &str) -> Vec<f64> {
    v[key]["values"]
        .as_array()
        .unwrap_or_else(|| panic!("{key}.values is an array"))
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// The rows of a 2-D field `v[key]["values"]`.
pub fn rows(v: &Value, key: &str) -> Vec<Vec<f64>> {
    v[key]["values"]
        .as_array()
        .unwrap_or_else(|| panic!("{key}.values is an array"))
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect()
}

/// A scalar field `v[key]["value"]`.
pub fn scalar(v: &Value, key: &str) -> f64 {
    v[key]["value"]
        .as_f64()
        .unwrap_or_else(|| panic!("{key}.value"))
}

/// `tabulated_engine` JSON from an ADVISOR fuel-converter file (units as the file states:
/// rad/s, N·m, g/s, J/g, g/l). Where the map has no zero-torque column the adapter gives the
/// idle fuel as the map's value at the lowest speed and torque (an upper bound), as the
/// shipped copies do. Closed-throttle torque (negative in ADVISOR) becomes drag.
pub fn engine(fc: &Value) -> Value {
    assert_eq!(fc["speed_breakpoints"]["units"], "rad/s");
    assert_eq!(fc["torque_breakpoints"]["units"], "N*m");
    assert_eq!(fc["fuel_map"]["units"], "g/s");
    assert_eq!(fc["fuel_density"]["units"], "g/l");
    let speeds = values(fc, "speed_breakpoints");
    let fuel = rows(fc, "fuel_map");
    let drag: Vec<f64> = values(fc, "closed_throttle_torque")
        .iter()
        .map(|t| t.abs())
        .collect();
    let mut e = json!({
        "type": "tabulated_engine",
        "speed_breakpoints_rad_s": speeds,
        "torque_breakpoints_nm": values(fc, "torque_breakpoints"),
        "fuel_map_g_s": fuel,
        "wot_torque_nm": values(fc, "max_torque"),
        "drag_torque_nm": drag,
        "inertia_kg_m2": scalar(fc, "inertia"),
        "lhv_j_g": scalar(fc, "fuel_lhv"),
        "fuel_density_kg_l": scalar(fc, "fuel_density") / 1000.0,
        "idle_speed_rad_s": speeds[0],
    });
    if !values(fc, "torque_breakpoints").contains(&0.0) {
        e["idle_fuel_g_s"] = json!(fuel[0][0]);
    }
    e["displacement_l"] = fc["displacement_l"].clone();
    e
}

/// `tabulated_motor` JSON from an ADVISOR motor file; ADVISOR gives no DC voltage, so the
/// caller names one (the battery's nominal voltage).
pub fn motor(mc: &Value, rated_voltage_v: f64) -> Value {
    assert_eq!(mc["speed_breakpoints"]["units"], "rad/s");
    assert_eq!(mc["torque_breakpoints"]["units"], "N*m");
    let gen: Vec<f64> = values(mc, "max_gen_torque")
        .iter()
        .map(|t| t.abs())
        .collect();
    json!({
        "type": "tabulated_motor",
        "speed_breakpoints_rad_s": values(mc, "speed_breakpoints"),
        "torque_breakpoints_nm": values(mc, "torque_breakpoints"),
        "efficiency_map": rows(mc, "efficiency_map"),
        "max_torque_nm": values(mc, "max_torque"),
        "max_generating_torque_nm": gen,
        "inertia_kg_m2": scalar(mc, "inertia"),
        "rated_voltage_v": rated_voltage_v,
    })
}

/// `tabulated_motor` JSON from ADVISOR's four-quadrant generator file: its efficiency map (not
/// its lossless input-power map), the speed >= 0 half, torque as output torque (ADVISOR's is
/// input torque, > 0 generating, so the columns reverse), the max torque both ways.
pub fn generator(gc: &Value, rated_voltage_v: f64) -> Value {
    let speeds = values(gc, "speed_breakpoints");
    let i0 = speeds
        .iter()
        .position(|w| *w == 0.0)
        .expect("a zero-speed row");
    let torques: Vec<f64> = values(gc, "torque_breakpoints")
        .iter()
        .rev()
        .map(|t| -t)
        .collect();
    let eff: Vec<Vec<f64>> = rows(gc, "efficiency_map")[i0..]
        .iter()
        .map(|r| r.iter().rev().copied().collect())
        .collect();
    let max = values(gc, "max_torque")[i0..].to_vec();
    json!({
        "type": "tabulated_motor",
        "speed_breakpoints_rad_s": speeds[i0..].to_vec(),
        "torque_breakpoints_nm": torques,
        "efficiency_map": eff,
        "max_torque_nm": max,
        "max_generating_torque_nm": max,
        "inertia_kg_m2": scalar(gc, "inertia"),
        "rated_voltage_v": rated_voltage_v,
    })
}

/// The SOC window the shipped battery modules carry (the data files give none).
pub const SOC_WINDOW: (f64, f64, f64) = (0.3, 0.8, 0.5);

fn lerp_at(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let i = (0..xs.len() - 1)
        .find(|&i| xs[i] <= x && x <= xs[i + 1])
        .expect("inside the breakpoints");
    let f = (x - xs[i]) / (xs[i + 1] - xs[i]);
    ys[i] + f * (ys[i + 1] - ys[i])
}

/// The power limits the shipped modules give, from ADVISOR's module voltage limits: the least
/// over the SOC window of `V_min·(V_oc − V_min)/R_dis` and `V_max·(V_max − V_oc)/R_chg`, on a
/// 1001-point grid plus the breakpoints inside, rounded down to 0.1 W.
pub fn voltage_limited_powers(
    soc: &[f64],
    voc: &[f64],
    r_dis: &[f64],
    r_chg: &[f64],
    (v_min, v_max): (f64, f64),
) -> (f64, f64) {
    let (lo, hi, _) = SOC_WINDOW;
    let mut pts: Vec<f64> = (0..=1000)
        .map(|k| lo + (hi - lo) * f64::from(k) / 1000.0)
        .chain(soc.iter().copied().filter(|s| (lo..=hi).contains(s)))
        .collect();
    pts.sort_by(f64::total_cmp);
    let least = |f: &dyn Fn(f64) -> f64| pts.iter().map(|s| f(*s)).fold(f64::INFINITY, f64::min);
    let dis = least(&|s| v_min * (lerp_at(soc, voc, s) - v_min) / lerp_at(soc, r_dis, s));
    let chg = least(&|s| v_max * (v_max - lerp_at(soc, voc, s)) / lerp_at(soc, r_chg, s));
    ((dis * 10.0).floor() / 10.0, (chg * 10.0).floor() / 10.0)
}

fn module(
    soc: Vec<f64>,
    voc: Vec<f64>,
    r_dis: Vec<f64>,
    r_chg: Vec<f64>,
    ah: f64,
    volts: (f64, f64),
) -> Value {
    let (lo, hi, start) = SOC_WINDOW;
    let (dis, chg) = voltage_limited_powers(&soc, &voc, &r_dis, &r_chg, volts);
    json!({
        "type": "internal_resistance_battery",
        "soc_breakpoints": soc,
        "open_circuit_voltage_v": voc,
        "discharge_resistance_ohm": r_dis,
        "charge_resistance_ohm": r_chg,
        "capacity_ah": ah,
        "nominal_voltage_v": 7.2,
        "soc_min": lo, "soc_max": hi, "soc_initial": start,
        "max_discharge_power_w": dis,
        "max_charge_power_w": chg,
    })
}

/// One module of ADVISOR's `ESS_NIMH6` (its 25 °C row) as an `internal_resistance_battery`.
pub fn nimh6_module(es: &Value) -> Value {
    assert_eq!(values(es, "temperature_breakpoints")[1], 25.0);
    let row = |k: &str| rows(es, k)[1].clone();
    let volts = (scalar(es, "min_volts"), scalar(es, "max_volts"));
    module(
        values(es, "soc_breakpoints"),
        row("voc"),
        row("r_dis"),
        row("r_chg"),
        values(es, "max_ah_cap")[1],
        volts,
    )
}

/// One module of ADVISOR's RC-model file `ESS_NiMH7_rc_temp` at 26 °C, its resistance the RC
/// model's quasi-steady value `R_t + a²·R_e + b²·R_c`, `a = C_b/(C_b + C_c)`, `b = 1 − a`.
pub fn nimh7_rc_module(ess: &Value) -> Value {
    let v = &ess["variables"];
    let list = |x: &Value| -> Vec<f64> {
        x.as_array()
            .expect("list")
            .iter()
            .map(|n| n.as_f64().expect("number"))
            .collect()
    };
    let k = list(&v["ess_tmp"])
        .iter()
        .position(|t| *t == 26.0)
        .expect("26 C");
    let row = |key: &str| list(&v[key][k]);
    let (cb, cc) = (list(&v["ess_cb"])[k], list(&v["ess_cc"])[k]);
    let (a, b) = (cb / (cb + cc), cc / (cb + cc));
    let r: Vec<f64> = row("ess_rt")
        .iter()
        .zip(row("ess_re"))
        .zip(row("ess_rc"))
        .map(|((rt, re), rc)| rt + a * a * re + b * b * rc)
        .collect();
    let volts = (
        v["ess_min_volts"].as_f64().expect("V"),
        v["ess_max_volts"].as_f64().expect("V"),
    );
    module(
        list(&v["ess_soc"]),
        row("ess_voc"),
        r.clone(),
        r,
        6.5,
        volts,
    )
}

/// `tabulated_cvt` JSON from an ADVISOR CVT file whose overall ratios hold `final_drive`
/// (5.83 for the Subaru Justy, 1 where the file does not give it): gearbox ratios = overall
/// / final drive, listed upwards with their maps; the efficiencies include the final drive.
pub fn cvt(tx: &Value, final_drive: f64) -> Value {
    assert_eq!(tx["input_speed_breakpoints"]["units"], "rad/s");
    assert_eq!(tx["input_torque_breakpoints"]["units"], "N*m");
    assert_eq!(
        scalar(tx, "fd_ratio"),
        1.0,
        "ADVISOR folds the final drive in"
    );
    assert_eq!(scalar(tx, "gb_inertia"), 0.0);
    let mut ratios: Vec<f64> = values(tx, "ratios")
        .iter()
        .map(|r| r / final_drive)
        .collect();
    let mut maps: Vec<Value> = tx["efficiency_maps"]["values"]
        .as_array()
        .expect("maps")
        .clone();
    ratios.reverse();
    maps.reverse();
    json!({
        "type": "tabulated_cvt",
        "ratio_min": ratios[0],
        "ratio_max": ratios[ratios.len() - 1],
        "final_drive_ratio": final_drive,
        "final_drive_efficiency": 1.0,
        "primary_inertia_kg_m2": 0.0,
        "secondary_inertia_kg_m2": 0.0,
        "ratio_breakpoints": ratios,
        "input_speed_breakpoints_rad_s": values(tx, "input_speed_breakpoints"),
        "input_torque_breakpoints_nm": values(tx, "input_torque_breakpoints"),
        "efficiency_map": maps,
    })
}
