//! Plausibility warnings: values that pass validation but are probably a mistake (a unit off by
//! 1000, a fuel map no engine has, a table the wrong way round). Run once after loading, never
//! in the optimiser's loops; callers print them and go on.

use crate::{BatteryModel, EngineMap, FuelBasis, MotorMap};
use std::fmt;

/// One warning: the field (relative to the component until a caller prefixes it) and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// JSON path, e.g. `fuel_density_kg_l` (`engine.fuel_density_kg_l` once prefixed).
    pub path: String,
    /// The likely mistake, in words.
    pub message: String,
}

impl Warning {
    pub(crate) fn new(path: &str, message: String) -> Self {
        Self {
            path: path.to_owned(),
            message,
        }
    }

    /// The same warning one level further out: `prefix.path`.
    #[must_use]
    pub fn within(mut self, prefix: &str) -> Self {
        self.path = format!("{prefix}.{}", self.path);
        self
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

/// Liquid fuels: gasoline 0.72-0.78 kg/l, diesel 0.82-0.85, ethanol 0.79, LPG 0.51-0.58.
const DENSITY_KG_L: (f64, f64) = (0.45, 1.1);
/// Lower heating values from methanol (19.9 kJ/g) to hydrogen (120 kJ/g).
const LHV_J_G: (f64, f64) = (15_000.0, 125_000.0);
/// Peak brake efficiency of real engines is 0.30-0.45 (BSFC about 190-280 g/kWh on gasoline);
/// outside these bounds a unit is wrong, not the engine remarkable.
const ENGINE_ETA: (f64, f64) = (0.15, 0.5);

/// Warnings on an engine map: fuel density, heating value, brake efficiency, orientation.
pub fn engine(m: &EngineMap) -> Vec<Warning> {
    let mut out = Vec::new();
    let d = m.fuel_density_kg_l;
    // Values off by 1000 (ADVISOR's g/l, kJ/g) are already range errors of the kinds; what
    // passes them but no fuel has gets a warning.
    if !(DENSITY_KG_L.0..=DENSITY_KG_L.1).contains(&d) {
        out.push(Warning::new(
            "fuel_density_kg_l",
            format!(
                "{d} kg/l is outside what liquid fuels have (0.5-1.0 kg/l, gasoline about 0.745)"
            ),
        ));
    }
    let lhv = m.lhv_j_g;
    if !(LHV_J_G.0..=LHV_J_G.1).contains(&lhv) {
        out.push(Warning::new(
            "lhv_j_g",
            format!(
                "{lhv} J/g is outside what fuels have (20 000-120 000 J/g, gasoline about 43 000)"
            ),
        ));
    }
    if let Some((eta, w, t)) = best_efficiency(m) {
        let bsfc = 3.6e6 / (eta * lhv);
        let at = format!(
            "best brake efficiency {eta:.3} (BSFC {bsfc:.0} g/kWh) at {:.0} rpm, {t:.1} N·m",
            w * 30.0 / std::f64::consts::PI
        );
        if eta >= 1.0 {
            out.push(Warning::new("fuel_map_g_s", format!("{at}: above 1, more work than fuel energy; check that the map is in g/s and the breakpoints in rad/s and N·m")));
        } else if eta > ENGINE_ETA.1 {
            out.push(Warning::new("fuel_map_g_s", format!("{at}: beyond what engines do (0.30-0.45, BSFC 190-280 g/kWh); check the units of the map (g/s) and breakpoints (rad/s, N·m)")));
        } else if eta < ENGINE_ETA.0 {
            out.push(Warning::new("fuel_map_g_s", format!("{at}: far below what engines do (0.30-0.45); check the units of the map (g/s, not g/h or mg/s) and breakpoints (rad/s, N·m)")));
        }
    }
    out.extend(orientation(m));
    out
}

/// The highest brake efficiency on the map's grid points below WOT (and its speed, torque).
fn best_efficiency(m: &EngineMap) -> Option<(f64, f64, f64)> {
    let mut best: Option<(f64, f64, f64)> = None;
    for &w in m.fuel_g_s.xs() {
        for &t in m.fuel_g_s.ys() {
            if w > 0.0 && t > 0.0 {
                if let Ok(eta) = m.efficiency(w, t) {
                    if best.is_none_or(|b| eta > b.0) {
                        best = Some((eta, w, t));
                    }
                }
            }
        }
    }
    best
}

/// Neighbouring grid points below WOT where fuel does not rise with torque (same speed) or
/// with speed (same torque), reading the value at `(i, j)` from `z(i, j)`. A real map has none.
///
/// A map of fuel over power only ([`FuelBasis::PowerOnly`]) states its zero-torque column
/// apart, as the no-load fuel at any speed: that column is flat over speed and may lie above
/// the curve's fuel at the lowest loads (a braking engine that fuels its auxiliaries burns
/// more than one delivering 13 W), so its neighbours are not compared with it. Its loaded
/// nodes are checked as any map's: more torque or speed is more power, and so more fuel.
fn falls(m: &EngineMap, z: impl Fn(usize, usize) -> f64) -> usize {
    let (xs, ys) = (m.fuel_g_s.xs(), m.fuel_g_s.ys());
    let below = |i: usize, j: usize| m.max_torque_nm(xs[i]).is_ok_and(|wot| ys[j] <= wot);
    let stated_apart = |j: usize| match m.fuel_basis {
        FuelBasis::PowerOnly => ys[j] == 0.0,
        FuelBasis::SpeedTorque => false,
    };
    let mut n = 0;
    for i in 0..xs.len() {
        for j in 0..ys.len() {
            if !below(i, j) || stated_apart(j) {
                continue;
            }
            if j + 1 < ys.len() && below(i, j + 1) && z(i, j + 1) <= z(i, j) {
                n += 1;
            }
            if i + 1 < xs.len() && below(i + 1, j) && z(i + 1, j) <= z(i, j) {
                n += 1;
            }
        }
    }
    n
}

/// Fuel that falls with torque or speed below WOT, and whether the transposed square map would
/// rise everywhere: the likely reason then is rows and columns swapped. (Measured maps on evenly
/// spaced grids keep a plausible efficiency when transposed, so the efficiency alone cannot
/// tell; the values past WOT that land inside it do.)
fn orientation(m: &EngineMap) -> Option<Warning> {
    let (xs, ys, z) = (m.fuel_g_s.xs(), m.fuel_g_s.ys(), m.fuel_g_s.values());
    let given = falls(m, |i, j| z[(i, j)]);
    if given == 0 {
        return None;
    }
    let message = if xs.len() == ys.len() && falls(m, |i, j| z[(j, i)]) == 0 {
        format!("looks transposed: fuel falls with rising torque or speed at {given} places below WOT as given, and nowhere the other way round; fuel_map_g_s[i][j] must be at speed_breakpoints_rad_s[i] and torque_breakpoints_nm[j] (one row per speed)")
    } else {
        format!("fuel falls with rising torque or speed at {given} neighbouring grid points below WOT; real engines need more fuel for more torque and more speed")
    };
    Some(Warning::new("fuel_map_g_s", message))
}

/// Warnings on a motor map: efficiencies no machine reaches, a power limit in kW.
pub fn motor(m: &MotorMap, rated_voltage_v: f64) -> Vec<Warning> {
    let mut out = Vec::new();
    let mut best = 0.0_f64;
    for &w in m.loss_w.xs() {
        let Ok((lo, hi)) = m.torque_range_nm(w) else {
            continue;
        };
        for k in 1..=10 {
            for t in [hi * f64::from(k) / 10.0, lo * f64::from(k) / 10.0] {
                if w > 0.0 && t != 0.0 {
                    if let Ok(eta) = m.efficiency(w, t) {
                        best = best.max(eta);
                    }
                }
            }
        }
    }
    if best > 0.985 {
        out.push(Warning::new("efficiency_map", format!("peak efficiency {best:.3} is above what motors with their inverter reach (about 0.95-0.97)")));
    }
    if m.max_power_w < 500.0 {
        out.push(Warning::new(
            "max_power_w",
            format!(
                "{} W is tiny for a traction motor: kW given where W is expected?",
                m.max_power_w
            ),
        ));
    }
    if !(12.0..=1000.0).contains(&rated_voltage_v) {
        out.push(Warning::new(
            "rated_voltage_v",
            format!("{rated_voltage_v} V is outside what traction systems use (12-1000 V)"),
        ));
    }
    out
}

/// Warnings on a battery: energy against capacity × voltage, voltage against the OCV curve.
pub fn battery(b: &BatteryModel, capacity_ah: Option<f64>) -> Vec<Warning> {
    let mut out = Vec::new();
    if let Some(ah) = capacity_ah {
        let from_ah = ah * 3600.0 * b.nominal_voltage_v;
        let ratio = b.energy_capacity_j / from_ah;
        if !(0.5..=2.0).contains(&ratio) {
            out.push(Warning::new("energy_capacity_j", format!("{} J is {ratio:.3e} times capacity_ah · 3600 · nominal_voltage_v ({from_ah:.4e} J): a unit off (kJ, Wh, MJ)?", b.energy_capacity_j)));
        }
    }
    let voc_mid = b.voc_v.eval(0.5 * (b.soc_min + b.soc_max));
    let r = voc_mid / b.nominal_voltage_v;
    if !(0.7..=1.4).contains(&r) {
        out.push(Warning::new("open_circuit_voltage_v", format!("{voc_mid:.1} V in the middle of the SOC window against a nominal {} V: per cell given where the pack is expected?", b.nominal_voltage_v)));
    }
    let (socs, volts) = (b.voc_v.xs(), b.voc_v.ys());
    if let Some(i) = volts.windows(2).position(|w| w[1] < w[0]) {
        out.push(Warning::new("open_circuit_voltage_v", format!("falls from {} V at SOC {} to {} V at SOC {}: a cell's open-circuit voltage rises with its charge (the list reversed, or given from full to empty?)", volts[i], socs[i], volts[i + 1], socs[i + 1])));
    }
    let r_mid = b.r_discharge_ohm.eval(0.5 * (b.soc_min + b.soc_max));
    if r_mid > 10.0 {
        out.push(Warning::new("discharge_resistance_ohm", format!("{r_mid} Ω is far above a traction pack's (0.01-1 Ω): mΩ given where Ω is expected?")));
    }
    out
}
